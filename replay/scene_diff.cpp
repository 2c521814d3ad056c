#include "replay/scene_diff.h"

#include <cstdio>

namespace imc::replay {

namespace {

std::string vec(const float* v, int n) {
  std::string s = "(";
  char buf[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v[i]));
    s += (i ? "," : "");
    s += buf;
  }
  return s + ")";
}

}  // namespace

std::vector<std::string> scene_differences(const replica::Scene& expected,
                                           const replica::Scene& found, std::size_t limit) {
  std::vector<std::string> out;
  auto add = [&](std::string s) {
    if (out.size() < limit) out.push_back(std::move(s));
  };
  const mesh::Mesh& a = expected.mesh();
  const mesh::Mesh& b = found.mesh();
  auto count = [&](const char* what, std::uint32_t x, std::uint32_t y) {
    if (x != y)
      add(std::string(what) + ": expected " + std::to_string(x) + " found " + std::to_string(y));
  };
  count("vertex slots", a.vertex_slots(), b.vertex_slots());
  count("face slots", a.face_slots(), b.face_slots());
  count("half-edge slots", a.halfedge_slots(), b.halfedge_slots());
  count("free vertices", static_cast<std::uint32_t>(a.free_vertices().size()),
        static_cast<std::uint32_t>(b.free_vertices().size()));
  count("free faces", static_cast<std::uint32_t>(a.free_faces().size()),
        static_cast<std::uint32_t>(b.free_faces().size()));
  const std::uint32_t n = std::min(a.vertex_slots(), b.vertex_slots());
  for (std::uint32_t i = 0; i < n && out.size() < limit; ++i) {
    const mesh::VertexId v(i);
    const glm::vec3 pa = a.position(v), pb = b.position(v);
    if (pa != pb)
      add("vertex " + std::to_string(i) + " position: expected " + vec(&pa.x, 3) + " found " +
          vec(&pb.x, 3));
    const glm::vec4 ca = a.color(v), cb = b.color(v);
    if (ca != cb)
      add("vertex " + std::to_string(i) + " colour: expected " + vec(&ca.x, 4) + " found " +
          vec(&cb.x, 4));
  }
  const auto fa = a.free_vertices(), fb = b.free_vertices();
  for (std::size_t i = 0; i < std::min(fa.size(), fb.size()); ++i) {
    if (fa[i] != fb[i]) {
      add("free vertex list entry " + std::to_string(i) + ": expected " +
          std::to_string(fa[i].idx) + " found " + std::to_string(fb[i].idx));
      break;
    }
  }
  if (out.empty()) {
    const auto xa = expected.to_bytes(), xb = found.to_bytes();
    std::size_t i = 0;
    while (i < xa.size() && i < xb.size() && xa[i] == xb[i]) ++i;
    if (i < xa.size() || i < xb.size()) {
      add("canonical bytes (docs/scene_format.md) first differ at offset " + std::to_string(i) +
          " of " + std::to_string(xa.size()) + " / " + std::to_string(xb.size()) +
          " (modeller state)");
    }
  }
  return out;
}

}  // namespace imc::replay
