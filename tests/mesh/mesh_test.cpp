// Construction and traversal of the half-edge mesh (mesh/mesh.h).
#include <doctest/doctest.h>

#include <algorithm>
#include <set>

#include "mesh/mesh.h"
#include "mesh/validate.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

TEST_CASE("ids: default invalid, ordered, value accessor") {
  VertexId v;
  CHECK_FALSE(v.is_valid());
  CHECK(v.idx == 0xFFFFFFFFu);
  CHECK(VertexId(3) < VertexId(4));
  CHECK(VertexId(7).value() == 7u);
  CHECK(FaceId(2) == FaceId(2));
}

TEST_CASE("add_face links mates, keeps border outgoing half-edges") {
  Mesh m;
  const VertexId a = m.add_vertex({0, 0, 0}), b = m.add_vertex({1, 0, 0}),
                 c = m.add_vertex({0, 1, 0}), d = m.add_vertex({1, 1, 0});
  auto f0 = m.add_face(a, b, c);
  REQUIRE(f0.ok());
  auto f1 = m.add_face(b, d, c);
  REQUIRE(f1.ok());
  CHECK(validate(m).ok());
  const HalfEdgeId bc = m.find_halfedge(b, c), cb = m.find_halfedge(c, b);
  REQUIRE(bc.is_valid());
  REQUIRE(cb.is_valid());
  CHECK(m.mate(bc) == cb);
  CHECK(m.mate(cb) == bc);
  CHECK(m.is_border(m.find_halfedge(a, b)));
  for (VertexId v : {a, b, c, d}) {
    CHECK(m.is_border(v));
    CHECK(m.is_border(m.halfedge(v)));
  }
  CHECK(m.degree(a) == 2);
  CHECK(m.degree(b) == 3);
  CHECK(m.degree(c) == 3);
  CHECK(m.border_loops().size() == 1);
  CHECK(m.border_loop(m.border_loops()[0]).size() == 4);
}

TEST_CASE("add_face refuses non-manifold and flipped faces with the reason") {
  Mesh m;
  const VertexId a = m.add_vertex({0, 0, 0}), b = m.add_vertex({1, 0, 0}),
                 c = m.add_vertex({0, 1, 0}), d = m.add_vertex({1, 1, 0}),
                 e = m.add_vertex({2, 2, 0}), g = m.add_vertex({3, 2, 0});
  REQUIRE(m.add_face(a, b, c).ok());
  CHECK(m.add_face(a, b, d).error().message() ==
        "add_face: edge 0->1 already has a face (non-manifold edge or flipped orientation)");
  CHECK(m.add_face(a, e, g).error().message() == "add_face: vertex 0 would become non-manifold");
  CHECK(m.add_face(a, a, b).error().message() == "add_face: repeated vertex in (0, 0, 1)");
  CHECK(m.add_face(a, b, VertexId(99)).error().message() == "add_face: vertex 99 does not exist");
  CHECK(m.face_count() == 1);
  CHECK(validate(m).ok());
}

TEST_CASE("add_face(e,e) and add_face(e,v) close a fan") {
  Mesh m;
  const VertexId o = m.add_vertex({0, 0, 0});
  const VertexId n = m.add_vertex({0, 1, 0}), w = m.add_vertex({-1, 0, 0}),
                 e = m.add_vertex({1, 0, 0}), s = m.add_vertex({0, -1, 0});
  REQUIRE(m.add_face(o, n, w).ok());
  const HalfEdgeId on = m.find_halfedge(o, n);
  REQUIRE(on.idx == 0);
  REQUIRE(m.is_border(on));
  REQUIRE(m.add_face(on, e).ok());  // triangle (n, o, e)
  CHECK(m.face_vertices(FaceId(1)) == std::array<VertexId, 3>{n, o, e});
  CHECK(validate(m).ok());
  const HalfEdgeId e0 = m.find_halfedge(w, o);
  REQUIRE(e0.is_valid());
  const HalfEdgeId e1 = m.next_border(e0);
  REQUIRE(e1 == m.find_halfedge(o, e));
  CHECK(m.add_face(e1, e0).error().message() ==
        "add_face: half-edge 2 does not start where 4 ends");
  REQUIRE(m.add_face(e0, e1).ok());  // triangle (e, o, w) closes the fan of o
  CHECK(validate(m).ok());
  CHECK_FALSE(m.is_border(o));
  CHECK(m.degree(o) == 3);
  CHECK(m.add_face(on, s).error().message() == "add_face: half-edge 0 is not on a border");
  CHECK(m.add_face(o, w, s).error().message() ==
        "add_face: edge 0->2 already has a face (non-manifold edge or flipped orientation)");
  const VertexId x = m.add_vertex({-1, -1, 0});
  CHECK(m.add_face(o, s, x).error().message() == "add_face: vertex 0 would become non-manifold");
}

TEST_CASE("from_triangles: grid traversal, border vertices and loops") {
  Mesh m = fixtures::grid(4);
  CHECK(m.vertex_count() == 25);
  CHECK(m.face_count() == 32);
  CHECK(validate(m).ok());
  // Interior vertex 6 = (1,1): degree 6, ccw/cw inverse.
  const VertexId v(6);
  CHECK_FALSE(m.is_border(v));
  CHECK(m.degree(v) == 6);
  const auto out = m.outgoing_halfedges(v);
  CHECK(out.size() == 6);
  for (HalfEdgeId h : out) {
    CHECK(m.origin(h) == v);
    CHECK(m.vertex_cw(m.vertex_ccw(h)) == h);
    CHECK(m.face_cw(m.face_ccw(h)) == h);
  }
  // Corner (0,0) has one face: 2 neighbours; walking works from the border half-edge.
  CHECK(m.is_border(VertexId(0)));
  CHECK(m.degree(VertexId(0)) == 2);
  CHECK(m.adjacent_faces(VertexId(0)).size() == 1);
  // Border vertex (2,0) on an edge: 3 faces, 4 neighbours, all found.
  const VertexId b(2);
  CHECK(m.is_border(b));
  const auto nb = m.adjacent_vertices(b);
  CHECK(std::set<VertexId>(nb.begin(), nb.end()) ==
        std::set<VertexId>{VertexId(1), VertexId(3), VertexId(6), VertexId(7)});
  CHECK(m.adjacent_faces(b).size() == 3);
  for (VertexId w : nb)
    CHECK((m.find_halfedge(b, w).is_valid() || m.find_halfedge(w, b).is_valid()));
  // One border loop of 16 edges, consistent next/prev.
  const auto loops = m.border_loops();
  REQUIRE(loops.size() == 1);
  const auto loop = m.border_loop(loops[0]);
  CHECK(loop.size() == 16);
  for (HalfEdgeId h : loop) {
    CHECK(m.is_border(h));
    CHECK(m.origin(m.next_border(h)) == m.target(h));
    CHECK(m.prev_border(m.next_border(h)) == h);
  }
}

TEST_CASE("from_triangles: closed sphere has no border and degree 5/6") {
  Mesh m = fixtures::icosphere(2);
  CHECK(m.face_count() == 320);
  CHECK(validate(m).ok());
  CHECK(m.border_loops().empty());
  std::uint32_t deg5 = 0;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const auto d = m.degree(VertexId(i));
    CHECK((d == 5 || d == 6));
    deg5 += d == 5 ? 1 : 0;
  }
  CHECK(deg5 == 12);
}

TEST_CASE("from_triangles errors name the triangle or vertex") {
  const std::vector<glm::vec3> p(5, glm::vec3(0.0f));
  CHECK(Mesh::from_triangles(p, std::vector<std::uint32_t>{0, 1}).error().message() ==
        "from_triangles: index count 2 is not a multiple of 3");
  CHECK(Mesh::from_triangles(p, std::vector<std::uint32_t>{0, 1, 2, 0, 1, 7}).error().message() ==
        "from_triangles: triangle 1: vertex index 7 out of range (5 vertices)");
  CHECK(Mesh::from_triangles(p, std::vector<std::uint32_t>{0, 1, 1}).error().message() ==
        "from_triangles: triangle 0 repeats a vertex (0, 1, 1)");
  CHECK(Mesh::from_triangles(p, std::vector<std::uint32_t>{0, 1, 2, 0, 1, 3}).error().message() ==
        "from_triangles: edge 0->1 is used by triangles 0 and 1 (non-manifold edge or inconsistent "
        "orientation)");
  // Bowtie: two triangles sharing only vertex 0.
  CHECK(Mesh::from_triangles(p, std::vector<std::uint32_t>{0, 1, 2, 0, 3, 4}).error().message() ==
        "from_triangles: vertex 0 is non-manifold (2 faces, 1 in one fan)");
}

TEST_CASE("from_triangles reports the smallest duplicated directed edge, its two lowest faces") {
  const std::vector<glm::vec3> p(9, glm::vec3(0.0f));
  // 5->6 is used twice (triangles 0 and 3), 2->7 twice (triangles 1 and 2): 2->7 is the
  // smaller (origin, target) and is named, whatever the triangle order.
  CHECK(Mesh::from_triangles(p, std::vector<std::uint32_t>{5, 6, 0, 2, 7, 1, 2, 7, 3, 5, 6, 4})
            .error()
            .message() ==
        "from_triangles: edge 2->7 is used by triangles 1 and 2 (non-manifold edge or "
        "inconsistent orientation)");
  // One edge in four faces, two each way (6->1 in 0 and 3, 1->6 in 1 and 2): the smaller
  // direction, 1->6.
  CHECK(Mesh::from_triangles(p, std::vector<std::uint32_t>{6, 1, 0, 1, 6, 2, 1, 6, 3, 6, 1, 4})
            .error()
            .message() ==
        "from_triangles: edge 1->6 is used by triangles 1 and 2 (non-manifold edge or "
        "inconsistent orientation)");
  // Vertex 0 in a closed fan (an octahedron's top) and a second, open fan: the fan of its
  // first face is counted.
  const std::vector<std::uint32_t> cone{0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 0, 5, 6};
  CHECK(Mesh::from_triangles(p, cone).error().message() ==
        "from_triangles: vertex 0 is non-manifold (5 faces, 4 in one fan)");
}

TEST_CASE("from_triangles: mates, border half-edges and fans on a shuffled grid") {
  // A 12x12 grid's triangles with the vertices renumbered and the faces shuffled: every
  // interior half-edge finds its mate, each border vertex's half-edge is its border one.
  const Mesh g = fixtures::grid(12);
  std::vector<glm::vec3> p;
  std::vector<std::uint32_t> perm(g.vertex_slots());
  for (std::uint32_t i = 0; i < perm.size(); ++i) perm[i] = (i * 37u) % perm.size();
  p.resize(perm.size());
  for (std::uint32_t i = 0; i < perm.size(); ++i) p[perm[i]] = g.position(VertexId(i));
  std::vector<std::uint32_t> tris;
  for (std::uint32_t k = 0; k < g.face_slots(); ++k) {
    const FaceId f((k * 61u) % g.face_slots());
    for (const VertexId v : g.face_vertices(f)) tris.push_back(perm[v.idx]);
  }
  auto m = Mesh::from_triangles(p, tris);
  REQUIRE(m);
  CHECK(validate(*m).ok());
  CHECK(m->face_count() == g.face_count());
  CHECK(m->border_loops().size() == 1);
  std::uint32_t border_vertices = 0;
  for (std::uint32_t v = 0; v < m->vertex_slots(); ++v) {
    const bool border = m->is_border(VertexId(v));
    border_vertices += border ? 1 : 0;
    CHECK(m->is_border(m->halfedge(VertexId(v))) == border);
  }
  CHECK(border_vertices == 4 * 12);
}

TEST_CASE("change journal: each consumer sees every touched element once per read") {
  Mesh m = fixtures::grid(2);
  ChangeCursor renderer, grid;
  CHECK(m.changes_since(renderer).everything);
  CHECK(m.changes_since(grid).everything);
  m.set_position(VertexId(4), {1, 1, 1});
  m.set_position(VertexId(4), {1, 2, 1});
  m.set_color(VertexId(1), {1, 0, 0, 1});
  auto c1 = m.changes_since(renderer);
  CHECK_FALSE(c1.everything);
  CHECK(std::vector<VertexId>(c1.vertices.begin(), c1.vertices.end()) ==
        std::vector<VertexId>{VertexId(4), VertexId(1)});
  m.set_position(VertexId(4), {0, 0, 0});
  auto c2 = m.changes_since(grid);  // grid consumer sees 4, 1 and then 4 again
  CHECK(std::vector<VertexId>(c2.vertices.begin(), c2.vertices.end()) ==
        std::vector<VertexId>{VertexId(4), VertexId(1), VertexId(4)});
  auto c3 = m.changes_since(renderer);
  CHECK(std::vector<VertexId>(c3.vertices.begin(), c3.vertices.end()) ==
        std::vector<VertexId>{VertexId(4)});
  CHECK(m.changes_since(renderer).vertices.empty());
}

TEST_CASE("change journal is bounded: compaction reports everything") {
  Mesh m = fixtures::grid(1);
  ChangeCursor c;
  (void)m.changes_since(c);
  ChangeCursor other;
  (void)m.changes_since(other);
  for (int i = 0; i < 10000; ++i) {
    m.set_position(VertexId(0), {static_cast<float>(i), 0, 0});
    (void)m.changes_since(other);  // a busy consumer forces a log entry per change
  }
  CHECK(m.changes_since(c).everything);
}

TEST_CASE(
    "change journal: a cursor from another Mesh object gets everything, never a read past the "
    "end") {
  Mesh busy = fixtures::grid(2);
  ChangeCursor cursor;
  (void)busy.changes_since(cursor);
  for (int i = 0; i < 20; ++i)
    busy.set_position(VertexId(static_cast<std::uint32_t>(i % 9)), {0, 0, static_cast<float>(i)});
  (void)busy.changes_since(cursor);  // cursor now points far into busy's journal
  Mesh fresh = fixtures::grid(2);    // e.g. the mesh a snapshot restore put in its place
  ChangeCursor other;
  (void)fresh.changes_since(other);  // same generation numbering as busy's
  fresh.set_position(VertexId(0), {1, 1, 1});
  const Changes c = fresh.changes_since(cursor);
  CHECK(c.everything);
  CHECK(c.vertices.empty());
}
