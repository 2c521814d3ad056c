// libFuzzer target: the PLY reader and the import that builds a Mesh from it
// (mesh/io_ply.h, mesh/import.h). Property: a file that builds is written back by
// write_ply into a file that parses again with the same positions and triangles.
#include <cstdlib>
#include <string_view>

#include "mesh/import.h"
#include "mesh/io_ply.h"

using namespace imc::mesh;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  auto parsed = parse_ply(in, "fuzz.ply");
  if (!parsed.ok()) return 0;
  ImportOptions options;
  options.target_radius = 0.0f;
  auto built = build_mesh(parsed.value(), "fuzz.ply", options);
  if (!built.ok()) return 0;
  const MeshData out = mesh_to_data(built.value().mesh);
  auto again = parse_ply(write_ply(out), "again.ply");
  if (!again.ok()) std::abort();
  if (again.value().positions != out.positions || again.value().triangles != out.triangles)
    std::abort();
  return 0;
}
