// Pipes (mesh/pipes.h): argument errors, tube geometry and its mapping to mesh
// elements, the turn limit, nearest-end selection, both ends, broken end rings.
#include <doctest/doctest.h>

#include <cmath>

#include "base/det_math.h"
#include "mesh/operations.h"
#include "mesh/pipes.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"

using namespace imc::mesh;

namespace {

PipeParams params() {
  PipeParams p;
  p.segment_length_m = 0.05f;
  p.max_turn_rad = 0.35f;
  p.end_snap_m = 0.1f;
  return p;
}

const glm::vec4 kRed(1, 0, 0, 1);

// Distance from p to the polyline.
float to_centreline(const Pipe& pipe, glm::vec3 p) {
  float best = 1e30f;
  for (std::size_t i = 0; i + 1 < pipe.centreline.size(); ++i) {
    const glm::vec3 a = pipe.centreline[i], b = pipe.centreline[i + 1];
    const float t = glm::clamp(glm::dot(p - a, b - a) / glm::dot(b - a, b - a), 0.0f, 1.0f);
    best = std::min(best, glm::length(p - (a + t * (b - a))));
  }
  return best;
}

void check_turns(const Pipe& pipe, float max_turn) {
  const float cos_max = static_cast<float>(std::cos(max_turn));
  for (std::size_t i = 0; i + 2 < pipe.centreline.size(); ++i) {
    const glm::vec3 u = glm::normalize(pipe.centreline[i + 1] - pipe.centreline[i]);
    const glm::vec3 v = glm::normalize(pipe.centreline[i + 2] - pipe.centreline[i + 1]);
    CHECK(glm::dot(u, v) >= cos_max - 1e-5f);
  }
}

}  // namespace

TEST_CASE("pipes: bad arguments are errors") {
  PipeSet set;
  Mesh m;
  PipeParams bad = params();
  bad.segment_length_m = 0.0f;
  CHECK(start_pipe(set, {}, 0.02f, kRed, bad).error().message() ==
        "pipe: segment_length_m must be finite and > 0, got 0");
  bad = params();
  bad.max_turn_rad = 2.0f;
  CHECK(begin_stroke(set, {}, 0.02f, kRed, bad).error().message() ==
        "pipe: max_turn_rad must be in (0, pi/2], got 2");
  bad = params();
  bad.min_sides = 2;
  CHECK(start_pipe(set, {}, 0.02f, kRed, bad).error().message() ==
        "pipe: sides must satisfy 3 <= min_sides <= max_sides <= 1024, got 2..64");
  bad = params();
  bad.max_segments_per_step = 5000;
  CHECK(start_pipe(set, {}, 0.02f, kRed, bad).error().message() ==
        "pipe: max_segments_per_step must be in [1, 4096], got 5000");
  bad = params();
  bad.end_snap_m = NAN;
  CHECK(begin_stroke(set, {}, 0.02f, kRed, bad).error().message() ==
        "pipe: end_snap_m must be finite and >= 0, got nan");
  CHECK(start_pipe(set, {}, -1.0f, kRed, params()).error().message() ==
        "pipe: radius_m must be finite and > 0, got -1");
  CHECK(start_pipe(set, {NAN, 0, 0}, 0.02f, kRed, params()).error().message() ==
        "pipe: point must be finite");
  CHECK(extend_pipe(set, m, {3, PipeSide::back}, {1, 0, 0}, params()).error().message() ==
        "pipe: no pipe 3 (0 pipes)");
  REQUIRE(start_pipe(set, {}, 0.02f, kRed, params()).ok());
  CHECK(extend_pipe(set, m, {0, PipeSide::back}, {INFINITY, 0, 0}, params()).error().message() ==
        "pipe: target must be finite");
  CHECK(set.pipes.size() == 1);
  CHECK(m.vertex_count() == 0);
}

TEST_CASE("pipes: a straight pipe is an open tube of rings, outward, coloured") {
  PipeSet set;
  Mesh m;
  auto end = start_pipe(set, {0, 1, 0}, 0.05f, kRed, params());
  REQUIRE(end.ok());
  CHECK(*end == PipeEndRef{0, PipeSide::back});
  CHECK(m.vertex_count() == 0);
  auto added = extend_pipe(set, m, *end, {0.525f, 1, 0}, params());
  REQUIRE(added.ok());
  CHECK(*added == 10);
  const Pipe& p = set.pipes[0];
  CHECK(p.sides == 6);  // round(2 pi 0.05 / 0.05) = 6
  REQUIRE(p.centreline.size() == 11);
  CHECK(p.centreline.back().x == doctest::Approx(0.5f));
  CHECK(m.vertex_count() == 11 * 6 + 2);  // rings and two caps
  CHECK(m.face_count() == 10 * 2 * 6 + 2 * 6);
  const auto report = validate(m);
  CHECK_MESSAGE(report.ok(), report.text());
  CHECK(m.border_loops().empty());  // closed
  const VertexId front_cap = end_cap(m, p, PipeSide::front),
                 back_cap = end_cap(m, p, PipeSide::back);
  REQUIRE(front_cap.is_valid());
  REQUIRE(back_cap.is_valid());
  CHECK(m.position(front_cap) == p.centreline.front());
  CHECK(m.position(back_cap) == p.centreline.back());
  CHECK(m.degree(back_cap) == 6);
  CHECK(p.front.ring.size() == 6);
  CHECK(p.back.ring.size() == 6);
  for (std::size_t j = 0; j < 6; ++j) {
    CHECK(glm::length(m.position(p.front.ring[j]) - p.centreline.front()) ==
          doctest::Approx(0.05f).epsilon(1e-5));
    CHECK(glm::length(m.position(p.back.ring[j]) - p.centreline.back()) ==
          doctest::Approx(0.05f).epsilon(1e-5));
  }
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) {
    CHECK(m.color(VertexId(v)) == kRed);
    if (VertexId(v) != front_cap && VertexId(v) != back_cap)
      CHECK(to_centreline(p, m.position(VertexId(v))) == doctest::Approx(0.05f).epsilon(1e-4));
  }
  double volume = 0.0;
  for (std::uint32_t f = 0; f < m.face_slots(); ++f) {  // normals point away from the axis
    const auto t = m.face_vertices(FaceId(f));
    volume += glm::dot(m.position(t[0]), glm::cross(m.position(t[1]), m.position(t[2]))) / 6.0;
    if (t[0] == front_cap || t[0] == back_cap) continue;
    const glm::vec3 a = m.position(t[0]), b = m.position(t[1]), c = m.position(t[2]);
    const glm::vec3 centroid = (a + b + c) / 3.0f;
    const glm::vec3 radial = centroid - glm::vec3(centroid.x, 1, 0);
    CHECK(glm::dot(glm::cross(b - a, c - a), radial) > 0.0f);
  }
  // A hexagonal prism: area 3 sqrt(3) / 2 r^2 times length 0.5.
  CHECK(volume == doctest::Approx(3 * std::sqrt(3.0) / 2 * 0.05 * 0.05 * 0.5).epsilon(1e-4));
  // Already within one segment of the target: nothing to add, nothing changes.
  const std::uint64_t before = full_state_hash(m);
  CHECK(*extend_pipe(set, m, *end, {0.52f, 1, 0}, params()) == 0);
  CHECK(full_state_hash(m) == before);
}

TEST_CASE("pipes: consecutive segments never turn by more than the limit") {
  for (float limit : {0.1f, 0.35f, 1.2f}) {
    PipeSet set;
    Mesh m;
    PipeParams pp = params();
    pp.max_turn_rad = limit;
    auto end = start_pipe(set, {0, 0, 0}, 0.02f, kRed, pp);
    REQUIRE(extend_pipe(set, m, *end, {0.5f, 0, 0}, pp).ok());
    // A target straight behind, then one off to the side and above: U-turns.
    REQUIRE(extend_pipe(set, m, *end, {-0.5f, 0.0f, 0.0f}, pp).ok());
    REQUIRE(extend_pipe(set, m, *end, {0.2f, 0.6f, -0.3f}, pp).ok());
    check_turns(set.pipes[0], limit);
    const auto report = validate(m);
    CHECK_MESSAGE(report.ok(), report.text());
    CHECK(glm::length(end_point(set.pipes[0], PipeSide::back) - glm::vec3(0.2f, 0.6f, -0.3f)) <
          pp.segment_length_m);
  }
}

TEST_CASE("pipes: a step is bounded by max_segments_per_step") {
  PipeSet set;
  Mesh m;
  PipeParams pp = params();
  pp.max_segments_per_step = 7;
  auto end = start_pipe(set, {0, 0, 0}, 0.02f, kRed, pp);
  CHECK(*extend_pipe(set, m, *end, {100.0f, 0, 0}, pp) == 7);
  CHECK(set.pipes[0].centreline.size() == 8);
}

TEST_CASE("pipes: a stroke extends the nearest end within the threshold, else starts a pipe") {
  PipeSet set;
  Mesh m;
  const PipeParams pp = params();
  auto a = begin_stroke(set, {0, 0, 0}, 0.02f, kRed, pp);
  REQUIRE(extend_pipe(set, m, *a, {0.5f, 0, 0}, pp).ok());  // ends at x = 0 and 0.5
  auto b = begin_stroke(set, {0, 1, 0}, 0.02f, kRed, pp);
  CHECK(*b == PipeEndRef{1, PipeSide::back});
  REQUIRE(extend_pipe(set, m, *b, {0.0f, 1.5f, 0}, pp).ok());  // ends at y = 1 and 1.5
  CHECK(nearest_end(set, {0.45f, 0.02f, 0}, 0.1f) == PipeEndRef{0, PipeSide::back});
  CHECK(nearest_end(set, {-0.05f, 0, 0}, 0.1f) == PipeEndRef{0, PipeSide::front});
  CHECK(nearest_end(set, {0.0f, 1.46f, 0}, 0.1f) == PipeEndRef{1, PipeSide::back});
  CHECK(nearest_end(set, {0.0f, 0.96f, 0}, 0.1f) == PipeEndRef{1, PipeSide::front});
  CHECK_FALSE(nearest_end(set, {0.25f, 0.5f, 0}, 0.1f).has_value());
  // Between two ends the nearer wins; at equal distance the lower pipe index.
  CHECK(nearest_end(set, {0.0f, 0.51f, 0}, 1.0f) == PipeEndRef{1, PipeSide::front});
  CHECK(nearest_end(set, {0.0f, 0.5f, 0}, 1.0f) == PipeEndRef{0, PipeSide::front});
  auto c = begin_stroke(set, {0.5f, 0.05f, 0}, 0.02f, kRed, pp);
  CHECK(*c == PipeEndRef{0, PipeSide::back});
  auto d = begin_stroke(set, {3, 3, 3}, 0.02f, kRed, pp);
  CHECK(*d == PipeEndRef{2, PipeSide::back});
  CHECK(set.pipes.size() == 3);
}

TEST_CASE("pipes: both ends grow; the front keeps the winding and counts back") {
  PipeSet set;
  Mesh m;
  const PipeParams pp = params();
  auto end = start_pipe(set, {0, 0, 0}, 0.02f, kRed, pp);
  REQUIRE(*extend_pipe(set, m, *end, {0.21f, 0, 0}, pp) == 4);
  REQUIRE(*extend_pipe(set, m, {0, PipeSide::front}, {-0.2f, 0.0f, 0.1f}, pp) >= 3);
  const Pipe& p = set.pipes[0];
  CHECK(p.front_index == -static_cast<std::int32_t>(p.centreline.size() - 5));
  CHECK(p.centreline.front().x < -0.1f);
  const auto report = validate(m);
  CHECK_MESSAGE(report.ok(), report.text());
  CHECK(m.border_loops().empty());
  CHECK(m.face_count() == 2 * p.sides * (p.centreline.size() - 1) + 2 * p.sides);
  CHECK(m.vertex_count() == p.sides * p.centreline.size() + 2);
  check_turns(p, pp.max_turn_rad);
}

TEST_CASE("pipes: a broken end continues as a separate closed piece at the end point") {
  PipeSet set;
  Mesh m;
  const PipeParams pp = params();
  auto end = start_pipe(set, {0, 0, 0}, 0.02f, kRed, pp);
  REQUIRE(extend_pipe(set, m, *end, {0.2f, 0, 0}, pp).ok());
  // A tool merges two vertices of the back ring.
  const auto& ring = set.pipes[0].back.ring;
  const HalfEdgeId h = m.find_halfedge(ring[1], ring[0]);
  REQUIRE(h.is_valid());
  CollapseOptions opt;
  opt.min_normal_cos = -1.0f;
  REQUIRE(collapse_edge(m, h, m.position(ring[0]), opt) == OpStatus::ok);
  CHECK_FALSE(end_cap(m, set.pipes[0], PipeSide::back).is_valid());
  CHECK(end_cap(m, set.pipes[0], PipeSide::front).is_valid());
  const std::uint32_t faces = m.face_count();
  REQUIRE(*extend_pipe(set, m, *end, {0.4f, 0, 0}, pp) == 4);
  const auto report = validate(m);
  CHECK_MESSAGE(report.ok(), report.text());
  CHECK(m.border_loops().empty());
  CHECK(m.face_count() == faces + 4 * 2 * set.pipes[0].sides + 2 * set.pipes[0].sides);
}

TEST_CASE("pipes: identical strokes give identical meshes and pipe sets") {
  auto run = [] {
    PipeSet set;
    Mesh m;
    const PipeParams pp = params();
    for (int k = 0; k < 5; ++k) {
      const float a = 0.7f * static_cast<float>(k);
      auto e = begin_stroke(set, {0.1f * k, 0, 0}, 0.01f + 0.005f * k, kRed, pp);
      REQUIRE(e.ok());
      for (int s = 1; s <= 6; ++s) {
        const auto sc = imc::base::det::sincos(a + 0.4f * static_cast<float>(s));
        REQUIRE(extend_pipe(set, m, *e,
                            {0.1f * k + 0.1f * s * sc.cos, 0.1f * s * sc.sin, 0.05f * s}, pp)
                    .ok());
      }
    }
    return std::pair{std::move(set), full_state_hash(m)};
  };
  const auto a = run(), b = run();
  CHECK(a.first == b.first);
  CHECK(a.second == b.second);
}
