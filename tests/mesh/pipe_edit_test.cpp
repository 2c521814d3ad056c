// Pipe editing (mesh/pipe_edit.h): delete, cut, shorten and radius change each leave
// closed, valid 2-manifold tubes and stable pipe ids; exact refusals; a broken tube is
// refused; the same edits give bit-identical meshes; nearest_segment's ties.
#include <doctest/doctest.h>

#include <cmath>

#include "base/rng.h"
#include "mesh/operations.h"
#include "mesh/pipe_edit.h"
#include "mesh/pipes.h"
#include "mesh/ply_meta.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"

using namespace imc::mesh;

namespace {

const glm::vec4 kBlue(0, 0, 1, 1);

// A straight pipe along +x from `from`: `segments` segments of 5 cm, 6 sides (r 5 cm).
void straight(PipeSet& set, Mesh& m, glm::vec3 from, std::uint32_t segments, float r = 0.05f) {
  const PipeParams pp;
  auto end = start_pipe(set, from, r, kBlue, pp);
  REQUIRE(end.ok());
  const float len = 0.05f * static_cast<float>(segments) + 0.025f;
  REQUIRE(*extend_pipe(set, m, *end, from + glm::vec3(len, 0, 0), pp) == segments);
}

void check_closed(const Mesh& m) {
  const auto report = validate(m);
  CHECK_MESSAGE(report.ok(), report.text());
  CHECK(m.border_loops().empty());
}

std::string error_of(const imc::base::Status& s) {
  return s ? std::string("ok") : s.error().message();
}

}  // namespace

TEST_CASE("pipe edit: delete removes the tube and keeps every id") {
  PipeSet set;
  Mesh m;
  straight(set, m, {0, 0, 0}, 4);
  straight(set, m, {0, 0.5f, 0}, 3);
  const Pipe second = set.pipes[1];
  REQUIRE(delete_pipe(set, m, 0).ok());
  check_closed(m);
  CHECK(set.pipes.size() == 2);
  CHECK(set.pipes[0] == Pipe{});
  CHECK(set.pipes[1] == second);
  CHECK(m.vertex_count() == 4 * 6 + 2);  // pipe 1 only
  CHECK(m.face_count() == 3 * 12 + 12);
  CHECK(pipe_rings(set, m, 1).ok());
  CHECK_FALSE(nearest_end(set, {0, 0, 0}, 0.1f).has_value());
  CHECK(error_of(delete_pipe(set, m, 0)) == "pipe 0: deleted");
  CHECK(error_of(delete_pipe(set, m, 2)) == "pipe edit: no pipe 2 (2 pipes)");
  REQUIRE(delete_pipe(set, m, 1).ok());
  CHECK(m.vertex_count() == 0);
  CHECK(m.face_count() == 0);
  // A pipe of one point has no mesh: it just becomes empty.
  REQUIRE(start_pipe(set, {1, 1, 1}, 0.05f, kBlue, PipeParams{}).ok());
  REQUIRE(delete_pipe(set, m, 2).ok());
  CHECK(set.pipes[2] == Pipe{});
}

TEST_CASE("pipe edit: cut takes out a segment and caps both parts; both still extend") {
  PipeSet set;
  Mesh m;
  straight(set, m, {0, 0, 0}, 10);
  const std::uint32_t faces = m.face_count(), vertices = m.vertex_count();
  auto cut = cut_pipe(set, m, 0, 4);
  REQUIRE(cut.ok());
  CHECK(*cut == 1);
  check_closed(m);
  CHECK(m.face_count() == faces);  // one strip (12) out, two caps (12) in
  CHECK(m.vertex_count() == vertices + 2);
  REQUIRE(set.pipes.size() == 2);
  CHECK(set.pipes[0].centreline.size() == 5);
  CHECK(set.pipes[1].centreline.size() == 6);
  CHECK(set.pipes[1].front_index == 5);
  CHECK(set.pipes[1].radius_m == set.pipes[0].radius_m);
  CHECK(pipe_rings(set, m, 0).ok());
  CHECK(pipe_rings(set, m, 1).ok());
  CHECK(end_cap(m, set.pipes[0], PipeSide::back).is_valid());
  CHECK(end_cap(m, set.pipes[1], PipeSide::front).is_valid());
  // The new ends are ordinary ends: extending them reuses their caps.
  REQUIRE(*extend_pipe(set, m, {0, PipeSide::back}, {0.2f, 0.3f, 0}, PipeParams{}) > 0);
  REQUIRE(*extend_pipe(set, m, {1, PipeSide::front}, {0.3f, -0.3f, 0}, PipeParams{}) > 0);
  check_closed(m);
  CHECK(pipe_rings(set, m, 0).ok());
  CHECK(pipe_rings(set, m, 1).ok());
  CHECK(cut_pipe(set, m, 1, 0).error().message() ==
        "pipe 1: cut segment must be in 1.." + std::to_string(segment_count(set.pipes[1]) - 2) +
            ", got 0");
  PipeSet short_set;
  Mesh s;
  straight(short_set, s, {0, 0, 0}, 2);
  CHECK(cut_pipe(short_set, s, 0, 1).error().message() ==
        "pipe 0: too short to cut (2 segments, a cut needs 3)");
}

TEST_CASE("pipe edit: shorten removes segments at one end and recaps it") {
  PipeSet set;
  Mesh m;
  straight(set, m, {0, 0, 0}, 8);
  const glm::vec3 front = set.pipes[0].centreline.front();
  REQUIRE(shorten_pipe(set, m, 0, PipeSide::back, 3).ok());
  check_closed(m);
  CHECK(set.pipes[0].centreline.size() == 6);
  CHECK(m.vertex_count() == 6 * 6 + 2);
  REQUIRE(shorten_pipe(set, m, 0, PipeSide::front, 2).ok());
  check_closed(m);
  CHECK(set.pipes[0].centreline.size() == 4);
  CHECK(set.pipes[0].front_index == 2);
  CHECK(set.pipes[0].centreline.front().x == doctest::Approx(front.x + 0.1f));
  CHECK(m.vertex_count() == 4 * 6 + 2);
  const VertexId cap = end_cap(m, set.pipes[0], PipeSide::front);
  REQUIRE(cap.is_valid());
  CHECK(m.position(cap) == set.pipes[0].centreline.front());
  CHECK(error_of(shorten_pipe(set, m, 0, PipeSide::back, 3)) ==
        "pipe 0: shorten count must be in 1..2, got 3");
  CHECK(error_of(shorten_pipe(set, m, 0, PipeSide::back, 0)) ==
        "pipe 0: shorten count must be in 1..2, got 0");
  REQUIRE(*extend_pipe(set, m, {0, PipeSide::front}, {-0.3f, 0, 0}, PipeParams{}) > 0);
  check_closed(m);
  CHECK(pipe_rings(set, m, 0).ok());
}

TEST_CASE("pipe edit: radius of the whole pipe or of a ring range") {
  PipeSet set;
  Mesh m;
  straight(set, m, {0, 0, 0}, 6);
  const std::uint64_t before = full_state_hash(m);
  REQUIRE(set_pipe_radius(set, m, 0, 2, 4, 0.02f).ok());
  check_closed(m);
  CHECK(set.pipes[0].radius_m == 0.05f);  // a range keeps the pipe's radius
  auto rings = pipe_rings(set, m, 0);
  REQUIRE(rings.ok());
  for (std::size_t i = 0; i < rings->rings.size(); ++i) {
    const float want = i >= 2 && i <= 4 ? 0.02f : 0.05f;
    for (VertexId v : rings->rings[i])
      CHECK(glm::length(m.position(v) - set.pipes[0].centreline[i]) ==
            doctest::Approx(want).epsilon(1e-5));
  }
  REQUIRE(set_pipe_radius(set, m, 0, 0, 6, 0.05f).ok());
  CHECK(set.pipes[0].radius_m == 0.05f);
  REQUIRE(set_pipe_radius(set, m, 0, 0, 6, 0.01f).ok());
  CHECK(set.pipes[0].radius_m == 0.01f);
  CHECK(set.pipes[0].sides == 6);
  CHECK(full_state_hash(m) != before);
  check_closed(m);
  CHECK(error_of(set_pipe_radius(set, m, 0, 4, 7, 0.02f)) ==
        "pipe 0: rings must satisfy first <= last <= 6, got 4..7");
  CHECK(error_of(set_pipe_radius(set, m, 0, 3, 2, 0.02f)) ==
        "pipe 0: rings must satisfy first <= last <= 6, got 3..2");
  CHECK(error_of(set_pipe_radius(set, m, 0, 0, 1, 0.0f)) ==
        "pipe edit: radius_m must be in (0, 1], got 0");
  CHECK(error_of(set_pipe_radius(set, m, 0, 0, 1, NAN)) ==
        "pipe edit: radius_m must be in (0, 1], got nan");
}

TEST_CASE("pipe edit: a tube a tool changed is refused, and a pipe without segments") {
  PipeSet set;
  Mesh m;
  straight(set, m, {0, 0, 0}, 4, 0.02f);
  const auto& ring = set.pipes[0].back.ring;
  const HalfEdgeId h = m.find_halfedge(ring[1], ring[0]);
  REQUIRE(h.is_valid());
  CollapseOptions opt;
  opt.min_normal_cos = -1.0f;
  REQUIRE(collapse_edge(m, h, m.position(ring[0]), opt) == OpStatus::ok);
  CHECK(error_of(delete_pipe(set, m, 0)) ==
        "pipe 0: its mesh is no longer an intact tube (ring 4)");
  CHECK(error_of(shorten_pipe(set, m, 0, PipeSide::front, 1)) ==
        "pipe 0: its mesh is no longer an intact tube (ring 4)");
  REQUIRE(start_pipe(set, {1, 1, 1}, 0.05f, kBlue, PipeParams{}).ok());
  CHECK(error_of(set_pipe_radius(set, m, 1, 0, 0, 0.02f)) == "pipe 1: has no segments");
}

TEST_CASE("pipe edit: seeded edit sequences stay valid and are bit-identical") {
  auto run = [](std::uint64_t seed) {
    imc::base::Rng rng(seed);
    PipeSet set;
    Mesh m;
    for (int k = 0; k < 4; ++k) straight(set, m, {0, 0.2f * k, 0}, 6 + 2 * k);
    for (int step = 0; step < 40; ++step) {
      const auto pipe = rng.below(static_cast<std::uint32_t>(set.pipes.size()));
      const std::uint32_t segments = segment_count(set.pipes[pipe]);
      switch (rng.next64() % 5) {
        case 0:
          if (rng.next64() % 4 == 0) (void)delete_pipe(set, m, pipe);
          break;
        case 1:
          (void)cut_pipe(set, m, pipe, segments < 3 ? 1u : 1u + rng.below(segments - 2));
          break;
        case 2:
          (void)shorten_pipe(set, m, pipe, rng.next64() % 2 ? PipeSide::back : PipeSide::front, 1);
          break;
        case 3:
          (void)set_pipe_radius(set, m, pipe, 0, segments / 2,
                                0.01f + 0.01f * static_cast<float>(rng.below(4)));
          break;
        default:
          if (segments > 0)
            (void)extend_pipe(set, m, {pipe, PipeSide::back},
                              end_point(set.pipes[pipe], PipeSide::back) + glm::vec3(0, 0, 0.16f),
                              PipeParams{});
      }
      const auto report = validate(m);
      REQUIRE_MESSAGE(report.ok(), report.text());
      REQUIRE(m.border_loops().empty());
      for (std::uint32_t i = 0; i < set.pipes.size(); ++i)
        if (segment_count(set.pipes[i]) > 0) REQUIRE(pipe_rings(set, m, i).ok());
    }
    return std::pair{set, full_state_hash(m)};
  };
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto a = run(seed), b = run(seed);
    CHECK(a.first == b.first);
    CHECK(a.second == b.second);
  }
}

TEST_CASE("pipe edit: nearest_segment takes the nearest centreline, ties to the lower id") {
  PipeSet set;
  Mesh m;
  straight(set, m, {0, 0, 0}, 4);
  straight(set, m, {0, 0.2f, 0}, 4);
  auto s = nearest_segment(set, {0.12f, 0.05f, 0}, 0.1f);
  REQUIRE(s.has_value());
  CHECK(s->pipe == 0);
  CHECK(s->segment == 2);
  CHECK(s->distance_m == doctest::Approx(0.05f));
  s = nearest_segment(set, {0.12f, 0.1f, 0}, 0.1f);  // equally far from both
  REQUIRE(s.has_value());
  CHECK(s->pipe == 0);
  s = nearest_segment(set, {0.12f, 0.16f, 0}, 0.1f);
  REQUIRE(s.has_value());
  CHECK(s->pipe == 1);
  CHECK_FALSE(nearest_segment(set, {0.12f, 1.0f, 0}, 0.1f).has_value());
  REQUIRE(delete_pipe(set, m, 0).ok());
  CHECK(nearest_segment(set, {0.12f, 0.05f, 0}, 0.1f)->pipe == 1);
}

TEST_CASE("pipe edit: a saved object keeps a deleted pipe's empty entry and a cut's parts") {
  PipeSet set;
  Mesh m;
  straight(set, m, {0, 0, 0}, 4);
  straight(set, m, {0, 0.5f, 0}, 6);
  REQUIRE(delete_pipe(set, m, 0).ok());
  REQUIRE(cut_pipe(set, m, 1, 2).ok());
  ImcObjectMeta meta;
  meta.kind = ObjectKind::pipes;
  meta.pipes = set;
  auto back = read_imc_ply(write_imc_ply(m, meta), "pipes.ply");
  REQUIRE_MESSAGE(back.ok(), (back.ok() ? std::string() : back.error().message()));
  REQUIRE(back->meta.has_value());
  const PipeSet& read = back->meta->pipes;
  REQUIRE(read.pipes.size() == 3);
  CHECK(read.pipes[0] == Pipe{});
  CHECK(read.pipes[1].centreline == set.pipes[1].centreline);
  CHECK(read.pipes[2].centreline == set.pipes[2].centreline);
  CHECK(read.pipes[2].front.ring.size() == 6);
}
