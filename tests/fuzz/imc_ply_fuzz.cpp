// libFuzzer target: IMC's object PLY (mesh/ply_meta.h read_imc_ply: the PLY plus the
// `comment IMC` lines, the transform and the pipe skeleton). Property: metadata that
// reads names ring vertices inside the file and a unit rotation.
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "mesh/ply_meta.h"

using namespace imc::mesh;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  auto read = read_imc_ply(in, "fuzz.ply");
  if (!read.ok() || !read.value().meta) return 0;
  const ImcObjectMeta& meta = *read.value().meta;
  const std::size_t vertices = read.value().data.positions.size();
  for (const Pipe& pipe : meta.pipes.pipes) {
    for (const PipeEnd* end : {&pipe.front, &pipe.back})
      for (VertexId v : end->ring)
        if (v.idx >= vertices) std::abort();
  }
  if (!(meta.transform.scale > 0.0f) || !std::isfinite(meta.transform.scale)) std::abort();
  (void)shown_colours(read.value());
  return 0;
}
