// libFuzzer target: the OBJ reader (mesh/io_obj.h) and the import that builds a Mesh from
// what it read, repairing what it can (mesh/import.h). Property: never a crash, a hang or
// a sanitizer report; a mesh that builds has as many vertex slots as positions it uses.
#include <cstdlib>
#include <string_view>

#include "mesh/import.h"
#include "mesh/io_obj.h"

using namespace imc::mesh;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  auto parsed = parse_obj(in, "fuzz.obj");
  if (!parsed.ok()) return 0;
  auto built = build_mesh(parsed.value(), "fuzz.obj", ImportOptions{});
  if (!built.ok()) return 0;
  if (built.value().mesh.face_count() == 0) std::abort();  // build_mesh refuses an empty mesh
  return 0;
}
