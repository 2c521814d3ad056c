// validate(): one test per invariant class, each breaking a good mesh on purpose and
// asserting the exact message.
#include <doctest/doctest.h>

#include <vector>

#include "base/rng.h"
#include "mesh/validate.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

TEST_CASE("validate: good meshes pass") {
  CHECK(validate(fixtures::grid(3)).ok());
  CHECK(validate(fixtures::tetrahedron()).ok());
  CHECK(validate(fixtures::icosphere(1)).text() == "ok");
}

TEST_CASE("validate: broken next/prev ring") {
  Mesh m = fixtures::tetrahedron();
  m.set_next(HalfEdgeId(0), HalfEdgeId(2));
  const auto r = validate(m);
  REQUIRE_FALSE(r.ok());
  CHECK(r.violations[0] == "half-edge 0: prev(next) is 1, expected 0");
}

TEST_CASE("validate: mate asymmetry and sharp mismatch") {
  Mesh m = fixtures::tetrahedron();
  const HalfEdgeId h(0), mt = m.mate(HalfEdgeId(0));
  m.set_sharp_flag(h, true);
  auto r = validate(m);
  REQUIRE(r.total == 2);
  CHECK(r.violations[0] == "half-edge 0: sharp flag differs from its mate's");
  m.set_sharp_flag(h, false);
  m.set_mate(mt, HalfEdgeId(4));
  r = validate(m);
  CHECK(r.violations[0] == "half-edge 0: mate(mate) is 4, expected 0");
}

TEST_CASE("validate: origin inconsistent with mate") {
  Mesh m = fixtures::tetrahedron();
  m.set_origin(HalfEdgeId(1), VertexId(3));
  const auto r = validate(m);
  REQUIRE_FALSE(r.ok());
  CHECK(r.text().find("half-edge 0: mate does not start at this half-edge's target") !=
        std::string::npos);
}

TEST_CASE("validate: vertex outgoing half-edge") {
  Mesh m = fixtures::grid(2);
  m.set_halfedge(VertexId(4), m.find_halfedge(VertexId(1), VertexId(4)));
  CHECK(validate(m).violations.at(0).starts_with("vertex 4: outgoing half-edge "));
  Mesh g = fixtures::grid(2);
  // Border vertex 1 pointed at an interior outgoing half-edge.
  const HalfEdgeId inner = g.find_halfedge(VertexId(1), VertexId(4));
  REQUIRE(inner.is_valid());
  g.set_halfedge(VertexId(1), inner);
  CHECK(validate(g).violations.at(0) ==
        "vertex 1: on a border but its outgoing half-edge is not the border one");
}

TEST_CASE("validate: face and half-edge orphans") {
  Mesh m = fixtures::tetrahedron();
  m.set_halfedge(FaceId(1), HalfEdgeId(0));
  const auto r = validate(m);
  CHECK(r.text().find("face 1: its half-edge 0 names face 0") != std::string::npos);
  CHECK(r.text().find("half-edge 3: not in the ring of its face 1") != std::string::npos);
}

TEST_CASE("validate: free list consistency") {
  Mesh m = fixtures::grid(1);
  const VertexId v = m.add_vertex({5, 5, 5});
  m.delete_vertex(v);
  CHECK(validate(m).ok());
  m.set_position(v, {1, 0, 0});
  CHECK(validate(m).violations.at(0) == "vertex 4: deleted slot is not reset");
  Mesh g = fixtures::grid(1);
  const VertexId w = g.new_vertex();
  g.delete_vertex(w);
  g.delete_vertex(w);  // listed twice
  CHECK(validate(g).violations.at(0) == "vertex free list[1]: vertex 4 listed twice");
  CHECK(validate(g).violations.at(1) == "vertex free list holds 2 ids but 1 slots are deleted");
}

TEST_CASE("validate: isolated vertices only when allowed, report truncation") {
  Mesh m = fixtures::grid(1);
  (void)m.add_vertex({9, 9, 9});
  CHECK(validate(m).ok());
  ValidateOptions strict;
  strict.allow_isolated_vertices = false;
  CHECK(validate(m, strict).text() == "vertex 4: is isolated (no faces)\n");
  Mesh t = fixtures::icosphere(1);
  for (std::uint32_t i = 0; i < 60; ++i) t.set_sharp_flag(HalfEdgeId(i * 3), true);
  ValidateOptions few;
  few.max_messages = 2;
  const auto r = validate(t, few);
  CHECK(r.violations.size() == 2);
  CHECK(r.total > 2);
  CHECK(r.text().ends_with("... and " + std::to_string(r.total - 2) + " more\n"));
}

TEST_CASE(
    "validate_records: arbitrary arrays never read out of range; the first violation is "
    "the same with stop_at_first") {
  imc::base::Rng rng(2026);
  auto id = [&rng](std::uint32_t slots) {
    const std::uint32_t pick = rng.below(10);
    if (pick == 0) return 0xFFFFFFFFu;           // none
    if (pick == 1) return slots + rng.below(5);  // just out of range
    return slots == 0 ? 0u : rng.below(slots);
  };
  for (int round = 0; round < 2000; ++round) {
    const std::uint32_t nv = rng.below(8), nh = rng.below(24), nf = rng.below(8);
    std::vector<Mesh::VertexRec> vs(nv);
    std::vector<Mesh::HalfEdgeRec> hs(nh);
    std::vector<Mesh::FaceRec> fs(nf);
    for (auto& v : vs) {
      v.out = HalfEdgeId(id(nh));
      v.deleted = rng.below(6) == 0;
    }
    for (auto& h : hs) {
      h.origin = VertexId(id(nv));
      h.next = HalfEdgeId(id(nh));
      h.prev = HalfEdgeId(id(nh));
      h.mate = HalfEdgeId(id(nh));
      h.face = FaceId(id(nf));
      h.sharp = rng.below(4) == 0;
      h.deleted = rng.below(8) == 0;
    }
    for (auto& f : fs) {
      f.halfedge = HalfEdgeId(id(nh));
      f.deleted = rng.below(6) == 0;
    }
    std::vector<VertexId> fv;
    for (std::uint32_t i = rng.below(3); i > 0; --i) fv.emplace_back(id(nv));
    const MeshRecords records{vs, hs, fs, fv, {}, {}, rng.below(30)};
    const ValidationReport all = validate_records(records);
    const ValidationReport first = validate_records(records, ValidateOptions{true, 50, true});
    REQUIRE(first.total == (all.ok() ? 0u : 1u));
    if (!all.ok()) CHECK(first.violations.front() == all.violations.front());
  }
}

TEST_CASE("validate_records: a mesh's own arrays give validate()'s report") {
  Mesh m = fixtures::tetrahedron();
  m.set_next(HalfEdgeId(0), HalfEdgeId(2));
  const ValidationReport direct = validate(m);
  const ValidationReport records = validate_records(
      {m.vertex_records(), m.halfedge_records(), m.face_records(), m.free_vertices(),
       m.free_halfedges(), m.free_faces(), m.sharp_halfedge_count()});
  CHECK(records.violations == direct.violations);
  CHECK(records.total == direct.total);
}
