// Edge split / collapse / flip and center_vertex (mesh/operations.h): exact effects,
// refusals, and invariants after tens of thousands of seeded random operations.
#include <doctest/doctest.h>

#include <array>

#include "base/rng.h"
#include "mesh/operations.h"
#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

// Two pyramids on the triangle e1 e2 e3 (T = 0 on top, B = 1 below).
Mesh bipyramid() {
  const std::vector<glm::vec3> p{
      {0, 1, 0}, {0, -1, 0}, {1, 0, 0}, {-0.5f, 0, -0.8f}, {-0.5f, 0, 0.8f}};
  const std::vector<std::uint32_t> idx{0, 2, 3, 0, 3, 4, 0, 4, 2, 1, 3, 2, 1, 4, 3, 1, 2, 4};
  return std::move(Mesh::from_triangles(p, idx).value());
}

// One random operation; returns its kind (0 split, 1 collapse, 2 flip, 3 centre) when
// it changed the mesh, -1 when it was refused or skipped. Splits stop above 1500
// faces so that collapses keep happening.
int random_op(Mesh& m, imc::base::Rng& rng) {
  const int kind = static_cast<int>(rng.below(4));
  if (kind == 3) {
    const VertexId v(rng.below(m.vertex_slots()));
    if (!m.is_live(v)) return -1;
    return center_vertex(m, v, 0.5f) == OpStatus::ok ? kind : -1;
  }
  const HalfEdgeId h(rng.below(m.halfedge_slots()));
  if (!m.is_live(h)) return -1;
  if (kind == 0) {
    if (m.face_count() > 1500) return -1;
    (void)split_edge(m, h, 0.25f + 0.5f * rng.unit());
    return kind;
  }
  if (kind == 1) {
    const VertexId b = m.target(h);
    const glm::vec3 p =
        is_feature(m, b) ? m.position(b) : (m.position(b) + m.position(m.origin(h))) * 0.5f;
    return collapse_edge(m, h, p) == OpStatus::ok ? kind : -1;
  }
  return flip_edge(m, h) == OpStatus::ok ? kind : -1;
}

std::uint64_t run_script(std::uint64_t seed, int ops) {
  Mesh m = fixtures::icosphere(2);
  imc::base::Rng rng(seed);
  for (int i = 0; i < ops; ++i) (void)random_op(m, rng);
  return state_hash(m);
}

}  // namespace

TEST_CASE("split_edge: interior edge adds one vertex, two faces, six half-edges") {
  Mesh m = fixtures::grid(2);
  const HalfEdgeId h = m.find_halfedge(VertexId(4), VertexId(5));
  REQUIRE(h.is_valid());
  REQUIRE_FALSE(m.is_border(h));
  const auto v0 = m.vertex_count(), f0 = m.face_count(), h0 = m.halfedge_count();
  m.set_color(VertexId(5), {0, 0, 0, 1});
  const VertexId v = split_edge(m, h);
  CHECK(validate(m).ok());
  CHECK(m.vertex_count() == v0 + 1);
  CHECK(m.face_count() == f0 + 2);
  CHECK(m.halfedge_count() == h0 + 6);
  CHECK(m.degree(v) == 4);
  CHECK(m.position(v) == glm::vec3(1.5f, 0.0f, 1.0f));
  CHECK(m.color(v) == glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  CHECK(m.find_halfedge(VertexId(4), v).is_valid());
  CHECK(m.find_halfedge(v, VertexId(5)).is_valid());
}

TEST_CASE("split_edge: border edge keeps the border and the sharp flag") {
  Mesh m = fixtures::grid(2);
  const HalfEdgeId h = m.find_halfedge(VertexId(1), VertexId(0));
  REQUIRE(h.is_valid());
  REQUIRE(m.is_border(h));
  m.set_sharp(h, true);
  const VertexId v = split_edge(m, h);
  CHECK(validate(m).ok());
  CHECK(m.is_border(v));
  CHECK(m.degree(v) == 3);
  CHECK(m.is_sharp(m.find_halfedge(VertexId(1), v)));
  CHECK(m.is_sharp(m.find_halfedge(v, VertexId(0))));
  CHECK(m.border_loop(m.border_loops()[0]).size() == 9);
}

TEST_CASE("collapse_edge: removes a vertex, two faces, six half-edges") {
  Mesh m = fixtures::icosphere(1);
  const HalfEdgeId h(0);
  const VertexId a = m.origin(h), b = m.target(h);
  const glm::vec3 mid = (m.position(a) + m.position(b)) * 0.5f;
  REQUIRE(collapse_edge(m, h, mid) == OpStatus::ok);
  CHECK(validate(m).ok());
  CHECK(m.vertex_count() == 41);
  CHECK(m.face_count() == 78);
  CHECK(m.halfedge_count() == 234);
  CHECK(m.is_deleted(a));
  CHECK(m.position(b) == mid);
  CHECK(m.free_vertices().back() == a);
  // The freed slots are reused by the next split, LIFO.
  const VertexId v = split_edge(m, m.halfedge(b));
  CHECK(v == a);
  CHECK(validate(m).ok());
}

TEST_CASE("collapse_edge: refusals name the reason and change nothing") {
  Mesh g = fixtures::grid(3);  // vertex (x, z) is z * 4 + x
  const auto before = serialize(g);
  const HalfEdgeId border = g.find_halfedge(VertexId(1), VertexId(0));
  REQUIRE(g.is_border(border));
  CHECK(collapse_edge(g, border, g.position(VertexId(0))) == OpStatus::border);
  const HalfEdgeId into_border = g.find_halfedge(VertexId(5), VertexId(1));
  REQUIRE(into_border.is_valid());
  CHECK(collapse_edge(g, into_border, glm::vec3(1.0f, 0.0f, 0.5f)) == OpStatus::border);
  const HalfEdgeId from_border = g.find_halfedge(VertexId(1), VertexId(5));
  CHECK(collapse_edge(g, from_border, g.position(VertexId(5))) == OpStatus::border);
  CollapseOptions tight;
  tight.max_edge_length = 1.2f;
  CHECK(collapse_edge(g, g.find_halfedge(VertexId(5), VertexId(6)), glm::vec3(1.5f, 0, 1), tight) ==
        OpStatus::too_long);
  CHECK(collapse_edge(g, g.find_halfedge(VertexId(5), VertexId(6)), glm::vec3(9, 0, 9)) ==
        OpStatus::fold_over);
  CHECK(describe(OpStatus::fold_over) == std::string("a face would fold over"));
  g.set_sharp(g.find_halfedge(VertexId(5), VertexId(6)), true);
  const auto sharp_before = serialize(g);
  CHECK(collapse_edge(g, g.find_halfedge(VertexId(5), VertexId(6)), glm::vec3(1.5f, 0, 1)) ==
        OpStatus::sharp);
  CHECK(collapse_edge(g, g.find_halfedge(VertexId(5), VertexId(9)), g.position(VertexId(9))) ==
        OpStatus::sharp);
  CHECK(collapse_edge(g, g.find_halfedge(VertexId(9), VertexId(5)), glm::vec3(1, 0, 1.5f)) ==
        OpStatus::sharp);
  CHECK(serialize(g) == sharp_before);
  // Allowed cases: along the border with allow_border, interior into a sharp vertex.
  CHECK(collapse_edge(g, g.find_halfedge(VertexId(9), VertexId(5)), g.position(VertexId(5))) ==
        OpStatus::ok);
  CollapseOptions along;
  along.allow_border = true;
  CHECK(collapse_edge(g, border, g.position(VertexId(0)), along) == OpStatus::ok);
  CHECK(validate(g).ok());
  CHECK(before != serialize(g));

  Mesh bp = bipyramid();
  CHECK(collapse_edge(bp, bp.find_halfedge(VertexId(2), VertexId(3)), bp.position(VertexId(3))) ==
        OpStatus::link_condition);
  Mesh t = fixtures::tetrahedron();
  CHECK(collapse_edge(t, HalfEdgeId(0), t.position(t.target(HalfEdgeId(0)))) ==
        OpStatus::degenerate);
  CHECK(collapse_edge(t, HalfEdgeId(999), glm::vec3(0)) == OpStatus::not_live);
}

TEST_CASE("flip_edge: grid diagonal, refusals, criteria") {
  Mesh g = fixtures::grid(2);
  // Diagonal of the first interior quad: 1->3? vertices (x,z) -> z*3+x; quad (1,0)-(2,1).
  const HalfEdgeId diag = g.find_halfedge(VertexId(4), VertexId(2));
  REQUIRE(diag.is_valid());
  REQUIRE_FALSE(g.is_border(diag));
  CHECK(flip_edge(g, diag) == OpStatus::ok);
  CHECK(validate(g).ok());
  CHECK_FALSE(g.find_halfedge(VertexId(4), VertexId(2)).is_valid());
  CHECK((g.find_halfedge(VertexId(1), VertexId(5)).is_valid() ||
         g.find_halfedge(VertexId(5), VertexId(1)).is_valid()));
  CHECK(flip_edge(g, g.find_halfedge(VertexId(1), VertexId(0))) == OpStatus::border);
  Mesh bp = bipyramid();
  CHECK(flip_edge(bp, bp.find_halfedge(VertexId(0), VertexId(2))) == OpStatus::edge_exists);
  Mesh s = fixtures::grid(2);
  s.set_sharp(s.find_halfedge(VertexId(4), VertexId(2)), true);
  CHECK(flip_edge(s, s.find_halfedge(VertexId(4), VertexId(2))) == OpStatus::sharp);
  // Delaunay: a thin rhombus flips to the short diagonal.
  const std::vector<glm::vec3> p{{-2, 0, 0}, {2, 0, 0}, {0, 0, -0.5f}, {0, 0, 0.5f}};
  const std::vector<std::uint32_t> idx{0, 1, 2, 1, 0, 3};  // long diagonal 0-1, ccw from +y
  Mesh r = std::move(Mesh::from_triangles(p, idx).value());
  const HalfEdgeId longd = r.find_halfedge(VertexId(0), VertexId(1));
  CHECK(flip_improves_delaunay(r, longd));
  CHECK(flip_edge(r, longd) == OpStatus::ok);
  CHECK_FALSE(flip_improves_delaunay(r, r.find_halfedge(VertexId(2), VertexId(3)).is_valid()
                                            ? r.find_halfedge(VertexId(2), VertexId(3))
                                            : r.find_halfedge(VertexId(3), VertexId(2))));
  // Valence: on a level-1 icosphere every flip moves degrees away from 6 at 5-vertices.
  Mesh ico = fixtures::icosphere(1);
  std::uint32_t improving = 0;
  for (std::uint32_t i = 0; i < ico.halfedge_slots(); ++i)
    improving += flip_improves_valence(ico, HalfEdgeId(i)) ? 1 : 0;
  CHECK(improving == 0);
}

TEST_CASE("center_vertex: tangential move only, never on border or sharp") {
  Mesh g = fixtures::grid(2);
  g.set_position(VertexId(4), {1.4f, 0.0f, 0.8f});
  CHECK(center_vertex(g, VertexId(4), 1.0f) == OpStatus::ok);
  const glm::vec3 p = g.position(VertexId(4));
  CHECK(p.y == 0.0f);  // flat grid: the normal is +y, the move stays in the plane
  CHECK(glm::length(p - glm::vec3(1, 0, 1)) < glm::length(glm::vec3(0.4f, 0, -0.2f)));
  CHECK(center_vertex(g, VertexId(1), 0.5f) == OpStatus::border);
  g.set_sharp(g.find_halfedge(VertexId(4), VertexId(5)), true);
  CHECK(center_vertex(g, VertexId(4), 0.5f) == OpStatus::sharp);
}

TEST_CASE("random operations keep every invariant; incremental hash equals full") {
  for (std::uint64_t seed : {1ull, 2ull}) {
    Mesh m = seed == 1 ? fixtures::icosphere(2) : fixtures::grid(12, 0.1f);
    imc::base::Rng rng(seed);
    std::array<std::uint32_t, 4> applied{};
    for (int i = 0; i < 20000; ++i) {
      const int k = random_op(m, rng);
      if (k >= 0) ++applied[k];
      if (i % 1000 == 999) {
        const auto r = validate(m);
        REQUIRE_MESSAGE(r.ok(), "after op " << i << ": " << r.text());
        REQUIRE(state_hash(m) == full_state_hash(m));
      }
    }
    MESSAGE("seed " << seed << ": splits " << applied[0] << ", collapses " << applied[1]
                    << ", flips " << applied[2] << ", centres " << applied[3] << ", faces "
                    << m.face_count());
    for (std::uint32_t n : applied) CHECK(n > 1000);
    CHECK(state_hash(m) == hash_of_bytes(serialize(m)).value());
    auto back = deserialize(serialize(m));
    REQUIRE(back.ok());
    CHECK(serialize(*back) == serialize(m));
  }
}

TEST_CASE("random operation script: bit-identical between runs, golden hash") {
  const std::uint64_t a = run_script(42, 5000);
  CHECK(a == run_script(42, 5000));
  CHECK(a != run_script(43, 5000));
  // Regression golden: hash of the fixed script above (seed 42, 5000 operations on a
  // level-2 icosphere), format version 1. A change means the operations or the format
  // changed behaviour; update only with a reason in the commit message.
  CHECK(a == 0x8bc0bd72add99af1ull);
}
