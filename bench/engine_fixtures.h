// Shared fixtures of the engine benches (bench/replica_apply_bench.cpp,
// bench/master_net_bench.cpp): a "master" Scene that stamps commands with check data
// and applies them as MasterCore does, the ~N-face sphere both benches time, and the
// percentile helper behind their p50/p99 counters. Header-only; not a bench program
// (bench/CMakeLists.txt builds only *_bench.cpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <variant>
#include <vector>

#include "protocol/command.h"
#include "replica/scene.h"

namespace imc::bench {

// Stamps `c` from the master's pre-state (seq, pre-state hash, ACTION vertex check),
// applies it there (must succeed) and returns it, as MasterCore does.
inline protocol::Command stamp(replica::Scene& master, protocol::Command c) {
  protocol::set_check_data(c, master.last_seq() + 1, master.hash());
  if (auto* a = std::get_if<protocol::Action>(&c); a && a->vertex_id != protocol::kNoVertex) {
    const glm::vec3 p = master.mesh().position(mesh::VertexId(a->vertex_id));
    a->vertex_position = {p.x, p.y, p.z};
    a->vertex_degree = master.mesh().degree(mesh::VertexId(a->vertex_id));
  }
  if (!master.apply(c)) std::abort();
  return c;
}

// A blob sphere of radius 0.3 m whose icosphere frequency gives about `faces` faces
// (20 n^2 faces; mean edge about 1.05 r / n), built through Scene::apply. Past about
// 620k faces the quality would fall below its 2 mm floor (kMinEdgeLengthM), so the
// radius grows instead, up to 0.36 m: about 900k faces, the most mesh::make_primitive
// makes at that edge length (kMaxPrimitiveFaces bounds its estimate).
inline replica::Scene sphere(std::int64_t faces) {
  double n = 1;
  while (20.0 * n * n < static_cast<double>(faces)) n += 1;
  const double radius = std::clamp(n * 0.002 / 1.2 * 1.001, 0.3, 0.36);
  replica::Scene s;
  stamp(s, protocol::SetQuality{.edge_length_m = static_cast<float>(radius * 1.2 / n)});
  protocol::Create c;
  c.kind = protocol::ModellerKind::blob;
  c.shape = protocol::BlobShape::sphere;
  c.centre = {0, 1.1f, -0.3f};
  c.size_m = static_cast<float>(radius);
  stamp(s, c);
  return s;
}

// The q-quantile (0..1) of v, nearest rank below; 0 for an empty v.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace imc::bench
