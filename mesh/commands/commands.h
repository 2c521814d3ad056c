// imc-mesh's subcommands (info, validate, hash, convert, remesh, simplify, primitive; see
// docs/mesh_files.md) as functions of their options: each reads and writes the mesh
// files it names and returns the text for stdout (a report, or --json's one object) and
// whether the mesh is valid, or the error that stopped it (the program prints
// "imc-mesh: <message>"; exit status 1 for both an error and an invalid mesh).
// mesh/cli only parses the flags into these options. Single-threaded; not on the
// replicated path.
#pragma once

#include <cstdint>
#include <string>

#include "base/error.h"

namespace imc::mesh::commands {

struct Output {
  std::string text;   // stdout
  bool valid = true;  // false: the mesh violates an invariant (the report lists them)
};

struct FileOptions {
  std::string path;
  float radius = 0.0f;  // > 0: scale to this bounding radius on import; 0 keeps the size
  float merge_distance = 0.0f;
  float sharp_angle_deg = 40.0f;
  bool strict = false;  // reject non-manifold input instead of repairing it
  bool json = false;
};

[[nodiscard]] base::Result<Output> info(const FileOptions& in);
[[nodiscard]] base::Result<Output> validate_file(const FileOptions& in);
[[nodiscard]] base::Result<Output> hash(const FileOptions& in);

struct ConvertOptions {
  FileOptions in;
  std::string out_path;
  bool ascii = false;  // PLY output as ascii instead of binary_little_endian
};
[[nodiscard]] base::Result<Output> convert(const ConvertOptions& o);

struct RemeshOptions {
  ConvertOptions io;
  float edge_length = 0.0f;      // (0, 1e6]
  std::uint32_t iterations = 3;  // at most kMaxIterations
  bool no_project = false;       // skip the projection onto the input after each round
};
inline constexpr std::uint32_t kMaxIterations = 100;  // a typo must not run for hours
[[nodiscard]] base::Result<Output> remesh_file(const RemeshOptions& o);

// simplify: colour-keeping quadric simplification (mesh/simplify.h) to --faces N or
// --ratio R of the input's faces, reporting the sampled Hausdorff distance and the
// colour difference to the input (mesh/surface_compare.h).
struct SimplifyFileOptions {
  ConvertOptions io;
  std::uint32_t faces = 0;        // target face count (0: use ratio)
  double ratio = 0.0;             // (0, 1]: target = round(ratio * input faces), at least 1
  bool no_color = false;          // the plain geometric quadric (the baseline)
  double color_weight = 0.02;     // mesh/simplify.h SimplifyOptions::color_weight
  std::uint32_t samples = 20000;  // face samples per surface for the error figures
};
[[nodiscard]] base::Result<Output> simplify_file(const SimplifyFileOptions& o);

struct PrimitiveOptions {
  std::string name;
  float edge_length = 0.05f;
  float radius = 0.3f;
  std::string out_path;  // optional: also write the mesh
  bool ascii = false;
  bool json = false;
};
[[nodiscard]] base::Result<Output> primitive(const PrimitiveOptions& o);

}  // namespace imc::mesh::commands
