// imc-mesh subcommands (info, validate, hash, convert, remesh, primitive) as plain
// functions: each prints its text or JSON report to stdout, errors to stderr, and
// returns the process exit code (0 ok, 1 bad input or invalid mesh). Program code
// only; single-threaded.
#pragma once

#include <cstdint>
#include <string>

namespace imc::mesh::cli {

struct FileOptions {
  std::string path;
  float radius = 0.0f;  // > 0: scale to this bounding radius on import; 0 keeps the size
  float merge_distance = 0.0f;
  float sharp_angle_deg = 40.0f;
  bool strict = false;  // reject non-manifold input instead of repairing it
  bool json = false;
};

int run_info(const FileOptions& in);
int run_validate(const FileOptions& in);
int run_hash(const FileOptions& in);

struct ConvertOptions {
  FileOptions in;
  std::string out_path;
  bool ascii = false;  // PLY output as ascii instead of binary_little_endian
};
int run_convert(const ConvertOptions& o);

struct RemeshOptions {
  ConvertOptions io;
  float edge_length = 0.0f;
  std::uint32_t iterations = 3;
  bool no_project = false;  // skip the projection onto the input after each round
};
int run_remesh(const RemeshOptions& o);

struct PrimitiveOptions {
  std::string name;
  float edge_length = 0.05f;
  float radius = 0.3f;
  std::string out_path;  // optional: also write the mesh
  bool ascii = false;
  bool json = false;
};
int run_primitive(const PrimitiveOptions& o);

}  // namespace imc::mesh::cli
