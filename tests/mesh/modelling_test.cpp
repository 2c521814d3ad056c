// Modelling operations (mesh/modelling.h): selection, exact drags, falloff, the
// selection following topology events, sculpt / landscape directions, paint blending.
// Seeded random sessions (all tools, pipes included) at the end of the file.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "base/det_math.h"
#include "base/rng.h"
#include "mesh/modelling.h"
#include "mesh/normals.h"
#include "mesh/operations.h"
#include "mesh/pipes.h"
#include "mesh/primitives.h"
#include "mesh/remesh.h"
#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

Mesh sphere(float l = 0.05f) {
  TessellationParams p;
  p.edge_length = l;
  return std::move(make_primitive(Shape::sphere, 0.3f, {}, p).value());
}

Mesh landscape() {
  TessellationParams p;
  p.edge_length = 0.05f;
  return std::move(make_landscape(1.0f, 1.0f, {}, p).value());
}

// The vertex nearest to p (test helper; tools get the picked vertex from the master).
VertexId nearest(const Mesh& m, glm::vec3 p) {
  VertexId best(0);
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v)
    if (glm::length(m.position(VertexId(v)) - p) < glm::length(m.position(best) - p))
      best = VertexId(v);
  return best;
}

void check_selection_shape(const DragSelection& s, const Mesh& m) {
  REQUIRE(s.distances.size() == s.vertices.size());
  REQUIRE(s.start.size() == s.vertices.size());
  for (std::size_t i = 0; i < s.vertices.size(); ++i) {
    CHECK(m.is_live(s.vertices[i]));
    if (i > 0) CHECK(s.vertices[i - 1] < s.vertices[i]);
  }
}

}  // namespace

TEST_CASE("modelling: bad arguments are errors and change nothing") {
  Mesh m = sphere();
  const std::uint64_t before = full_state_hash(m);
  CHECK(select_for_drag(m, VertexId(100000), 0.1f).error().message() ==
        "drag: vertex 100000 is not live");
  CHECK(select_for_drag(m, VertexId(0), 0.0f).error().message() ==
        "drag: radius_m must be finite and > 0, got 0");
  CHECK(select_region(m, VertexId(0), NAN, DistanceMetric::euclidean).error().message() ==
        "select: radius_m must be finite and > 0, got nan");
  CHECK(sculpt(m, VertexId(0), 0.1f, INFINITY).error().message() ==
        "sculpt: amount_m must be finite, got inf");
  CHECK(sculpt(m, VertexId(0), -1.0f, 0.01f).error().message() ==
        "sculpt: radius_m must be finite and > 0, got -1");
  CHECK(raise_landscape(m, VertexId(0), 0.1f, NAN).error().message() ==
        "landscape: amount_m must be finite, got nan");
  CHECK(paint(m, VertexId(0), 0.1f, {1, 0, 0, 1}, 1.5f).error().message() ==
        "paint: strength must be in [0, 1], got 1.5");
  CHECK(paint(m, VertexId(0), 0.1f, {NAN, 0, 0, 1}, 0.5f).error().message() ==
        "paint: rgba must be finite");
  auto sel = select_for_drag(m, VertexId(0), 0.1f);
  REQUIRE(sel.ok());
  const DragSelection copy = *sel;
  CHECK(drag_to(m, *sel, {0, NAN, 0}).error().message() == "drag: displacement must be finite");
  CHECK(drag_landscape_to(m, *sel, INFINITY).error().message() ==
        "drag: height_m must be finite, got inf");
  CHECK(*sel == copy);
  CHECK(full_state_hash(m) == before);
}

TEST_CASE("modelling: a selection is the connected region inside the radius, sorted by id") {
  Mesh m = sphere();
  const VertexId c = nearest(m, {0, 0.3f, 0});
  auto s = select_region(m, c, 0.12f, DistanceMetric::euclidean);
  REQUIRE(s.ok());
  REQUIRE(s->vertices.size() > 10);
  std::uint32_t inside = 0;
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v)
    inside += glm::length(m.position(VertexId(v)) - m.position(c)) < 0.12f;
  CHECK(s->vertices.size() == inside);  // a cap of a sphere is connected
  for (std::size_t i = 0; i < s->vertices.size(); ++i) {
    CHECK(s->distances[i] == glm::length(m.position(s->vertices[i]) - m.position(c)));
    CHECK(s->distances[i] < 0.12f);
    if (s->vertices[i] == c) CHECK(s->distances[i] == 0.0f);
  }
  // Horizontal distances ignore height: on a sphere's top the xz disc holds more.
  auto h = select_region(m, c, 0.12f, DistanceMetric::horizontal);
  CHECK(h->vertices.size() >= s->vertices.size());
}

TEST_CASE("modelling: a drag is a pure function of its total displacement") {
  Mesh m = sphere();
  const Mesh original = m;
  const VertexId c = nearest(m, {0.3f, 0, 0});
  auto sel = select_for_drag(m, c, 0.15f);
  REQUIRE(sel.ok());
  for (std::size_t i = 0; i < sel->vertices.size(); ++i)
    CHECK(sel->start[i] == m.position(sel->vertices[i]));
  const glm::vec3 d(0.02f, 0.01f, -0.015f);
  for (int step = 1; step <= 5; ++step) REQUIRE(drag_to(m, *sel, d * (0.2f * step)).ok());
  for (std::size_t i = 0; i < sel->vertices.size(); ++i) {
    const float w = imc::base::det::gaussian_falloff(sel->distances[i], 0.15f);
    CHECK(m.position(sel->vertices[i]) == sel->start[i] + w * (d * 1.0f));
  }
  CHECK(m.position(c) == original.position(c) + d);  // weight 1 at the picked vertex
  auto st = drag_to(m, *sel, {0, 0, 0});
  REQUIRE(st.ok());
  CHECK(st->moved == sel->vertices.size());
  CHECK(full_state_hash(m) == full_state_hash(original));
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v)
    CHECK(m.position(VertexId(v)) == original.position(VertexId(v)));
}

TEST_CASE("modelling: drag weights fall off monotonically with the stored distance") {
  Mesh m = landscape();
  const Mesh original = m;
  const VertexId c = nearest(m, {0, 0, 0});
  auto sel = select_for_drag(m, c, 0.3f, DistanceMetric::horizontal);
  REQUIRE(sel.ok());
  REQUIRE(drag_landscape_to(m, *sel, 0.1f).ok());
  std::vector<std::pair<float, float>> dh;  // (distance, height)
  for (std::size_t i = 0; i < sel->vertices.size(); ++i)
    dh.emplace_back(sel->distances[i], m.position(sel->vertices[i]).y);
  std::sort(dh.begin(), dh.end());
  CHECK(dh.front().second == 0.1f);
  for (std::size_t i = 1; i < dh.size(); ++i) CHECK(dh[i].second <= dh[i - 1].second);
  CHECK(dh.back().second > 0.0f);
  CHECK(dh.back().second >=
        0.1f * imc::base::det::gaussian_falloff(0.3f * 0.9999f, 0.3f));  // >= the rim weight
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) {  // landscape drags move along y only
    const glm::vec3 p = m.position(VertexId(v)), o = original.position(VertexId(v));
    CHECK(p.x == o.x);
    CHECK(p.z == o.z);
  }
}

TEST_CASE("modelling: follow_topology adds split vertices, drops collapsed ones, re-bases") {
  Mesh m = sphere();
  const VertexId c = nearest(m, {0, 0, 0.3f});
  auto sel = select_for_drag(m, c, 0.12f);
  REQUIRE(sel.ok());
  const glm::vec3 d(0, 0, 0.05f);
  REQUIRE(drag_to(m, *sel, d).ok());
  // Split an edge inside the selection by hand and report it.
  const VertexId a = sel->vertices[0];
  const HalfEdgeId h = m.halfedge(a);
  const VertexId b = m.target(h);
  const VertexId nv = split_edge(m, h);
  const std::size_t before = sel->vertices.size();
  const std::vector<VertexEvent> split{{VertexEvent::Kind::split, nv, a, b}};
  follow_topology(*sel, m, split);
  const auto it = std::find(sel->vertices.begin(), sel->vertices.end(), nv);
  REQUIRE(it != sel->vertices.end());
  const std::size_t k = static_cast<std::size_t>(it - sel->vertices.begin());
  const auto ia = std::find(sel->vertices.begin(), sel->vertices.end(), a) - sel->vertices.begin();
  const auto ib = std::find(sel->vertices.begin(), sel->vertices.end(), b) - sel->vertices.begin();
  const bool b_selected = static_cast<std::size_t>(ib) < sel->vertices.size();
  CHECK(sel->distances[k] ==
        (b_selected ? 0.5f * (sel->distances[ia] + sel->distances[ib]) : sel->distances[ia]));
  const float w = imc::base::det::gaussian_falloff(sel->distances[k], sel->radius_m);
  CHECK(sel->start[k] == m.position(nv) - w * d);
  CHECK(sel->vertices.size() == before + 1);
  // Collapse reported: the removed vertex leaves the selection.
  const std::vector<VertexEvent> gone{{VertexEvent::Kind::collapse, nv, a, VertexId()}};
  follow_topology(*sel, m, gone);
  CHECK(std::find(sel->vertices.begin(), sel->vertices.end(), nv) == sel->vertices.end());
  check_selection_shape(*sel, m);
}

TEST_CASE("modelling: a long drag with the step clean-up keeps the mesh valid and edges in band") {
  Mesh m = sphere();
  const VertexId c = nearest(m, {0, 0.3f, 0});
  const glm::vec3 original_tip = m.position(c);
  auto sel = select_for_drag(m, c, 0.2f);
  REQUIRE(sel.ok());
  std::uint32_t events = 0;
  for (int step = 1; step <= 20; ++step) {
    auto st = drag_to(m, *sel, {0, 0.015f * step, 0}, drag_step_cleanup());
    REQUIRE(st.ok());
    events += st->events;
    check_selection_shape(*sel, m);
  }
  CHECK(events > 20);
  const auto report = validate(m);
  CHECK_MESSAGE(report.ok(), report.text());
  const float hi = m.params().split_ratio * m.params().edge_length;
  for (VertexId v : sel->vertices)
    m.for_each_outgoing(v, [&](HalfEdgeId h) {
      CHECK(glm::length(m.position(m.target(h)) - m.position(m.origin(h))) <= hi);
    });
  // One more step at the same displacement without clean-up puts every entry on its
  // path; the entry at distance 0 is the picked vertex's, whichever vertex carries it,
  // and it still starts where the picked vertex was.
  const glm::vec3 picked_start = sel->start[static_cast<std::size_t>(
      std::find(sel->distances.begin(), sel->distances.end(), 0.0f) - sel->distances.begin())];
  CHECK(picked_start == original_tip);
  REQUIRE(drag_to(m, *sel, sel->displacement).ok());
  std::uint32_t on_tip = 0;
  for (std::size_t i = 0; i < sel->vertices.size(); ++i) {
    const float w = imc::base::det::gaussian_falloff(sel->distances[i], sel->radius_m);
    CHECK(glm::length(m.position(sel->vertices[i]) - (sel->start[i] + w * sel->displacement)) <
          1e-6f);
    if (sel->distances[i] == 0.0f) {
      ++on_tip;
      CHECK(sel->start[i] == picked_start);
      CHECK(m.position(sel->vertices[i]) == picked_start + sel->displacement);
    }
  }
  CHECK(on_tip == 1);
}

TEST_CASE("modelling: a drag cleaned up by the full tessellation follows its events") {
  Mesh m = sphere();
  const VertexId c = nearest(m, {0.3f, 0, 0});
  auto sel = select_for_drag(m, c, 0.2f);
  REQUIRE(sel.ok());
  std::uint32_t events = 0;
  for (int step = 1; step <= 12; ++step) {
    auto st = drag_to(m, *sel, {0.02f * step, 0.01f * step, 0}, region_tessellation());
    REQUIRE(st.ok());
    events += st->events;
    check_selection_shape(*sel, m);
  }
  CHECK(events > 10);
  const auto report = validate(m);
  CHECK_MESSAGE(report.ok(), report.text());
  const auto tip = std::find(sel->distances.begin(), sel->distances.end(), 0.0f);
  REQUIRE(tip != sel->distances.end());
  // The index, not the iterator: drag_to may replace the selection's arrays.
  const std::size_t k = static_cast<std::size_t>(tip - sel->distances.begin());
  const VertexId tip_vertex = sel->vertices[k];
  REQUIRE(drag_to(m, *sel, sel->displacement).ok());
  REQUIRE(sel->vertices[k] == tip_vertex);
  CHECK(m.position(sel->vertices[k]) == sel->start[k] + sel->displacement);
}

TEST_CASE("modelling: sculpt moves along the vertex normal only, push or pull") {
  for (float amount : {0.01f, -0.01f}) {
    Mesh m = sphere();
    const Mesh before = m;
    const VertexId c = nearest(m, {0, 0, -0.3f});
    auto st = sculpt(m, c, 0.1f, amount);
    REQUIRE(st.ok());
    CHECK(st->moved > 5);
    for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) {
      const VertexId id(v);
      const glm::vec3 delta = m.position(id) - before.position(id);
      if (delta == glm::vec3(0.0f)) continue;
      const glm::vec3 n = vertex_normal(before, id);
      CHECK(glm::length(glm::cross(delta, n)) < 1e-6f);
      CHECK((glm::dot(delta, n) > 0.0f) == (amount > 0.0f));
    }
    CHECK(glm::length(m.position(c) - before.position(c)) == doctest::Approx(0.01f).epsilon(1e-4));
  }
}

TEST_CASE("modelling: landscape raise and lower move along y only, most at the centre") {
  Mesh m = landscape();
  const Mesh before = m;
  const VertexId c = nearest(m, {0.1f, 0, 0.1f});
  REQUIRE(raise_landscape(m, c, 0.2f, 0.02f).ok());
  REQUIRE(raise_landscape(m, c, 0.2f, 0.02f).ok());
  float top = 0.0f;
  for (std::uint32_t v = 0; v < m.vertex_slots(); ++v) {
    const glm::vec3 p = m.position(VertexId(v)), o = before.position(VertexId(v));
    CHECK(p.x == o.x);
    CHECK(p.z == o.z);
    CHECK(p.y >= o.y);
    top = std::max(top, p.y);
  }
  CHECK(m.position(c).y == top);
  CHECK(top == doctest::Approx(0.04f));
  REQUIRE(raise_landscape(m, c, 0.2f, -0.05f).ok());
  CHECK(m.position(c).y == doctest::Approx(-0.01f));
}

TEST_CASE("modelling: paint blends towards the colour with falloff, clamped") {
  Mesh m = sphere();
  const VertexId c = nearest(m, {0, -0.3f, 0});
  const glm::vec4 sand(1, 0, 0, 0);
  auto st = paint(m, c, 0.1f, sand, 0.5f);
  REQUIRE(st.ok());
  CHECK(st->moved == st->selected);
  CHECK(m.color(c) == glm::vec4(1.0f, 0.5f, 0.5f, 0.5f));
  auto sel = select_region(m, c, 0.1f, DistanceMetric::euclidean);
  for (std::size_t i = 0; i < sel->vertices.size(); ++i) {
    const glm::vec4 col = m.color(sel->vertices[i]);
    CHECK(col.r == 1.0f);
    CHECK(col.g >= 0.5f);
    CHECK(col.g < 1.0f);
  }
  for (int k = 0; k < 40; ++k) REQUIRE(paint(m, c, 0.1f, sand, 1.0f).ok());
  CHECK(glm::length(m.color(c) - sand) < 1e-6f);
  const glm::vec4 far = m.color(nearest(m, {0, 0.3f, 0}));
  CHECK(far == Mesh::kDefaultColor);
}

// ---- seeded random tool sessions ---------------------------------------------------
namespace {

struct Session {
  Mesh mesh;
  PipeSet pipes;
};

// Between operations, `interleave` exercises everything a frame may do that is not
// state: the incremental hash, the normals, the journal, a snapshot round trip.
// `remesh` = false leaves out mesh/remesh tessellate (the golden hash below then
// depends only on this file's tools and mesh/operations).
void run_session(Session& s, std::uint64_t seed, std::uint32_t ops, bool interleave,
                 bool check_valid, bool remesh = true) {
  imc::base::Rng rng(seed);
  ChangeCursor cursor;
  const float l = s.mesh.params().edge_length;
  auto any_vertex = [&]() {
    for (int tries = 0; tries < 64; ++tries) {
      const VertexId v(rng.below(s.mesh.vertex_slots()));
      if (s.mesh.is_live(v) && !s.mesh.is_isolated(v)) return v;
    }
    for (std::uint32_t i = 0; i < s.mesh.vertex_slots(); ++i)
      if (s.mesh.is_live(VertexId(i)) && !s.mesh.is_isolated(VertexId(i))) return VertexId(i);
    return VertexId();
  };
  // Draws happen in statement order: the order in which function arguments (or the
  // arguments of a parenthesised constructor) are evaluated differs between gcc and
  // clang, while a braced list is evaluated left to right everywhere.
  auto signed_unit = [&] { return 2.0f * rng.unit() - 1.0f; };
  auto signed_vec = [&] { return glm::vec3{signed_unit(), signed_unit(), signed_unit()}; };
  const LocalTessellation remesh_region = remesh ? region_tessellation() : LocalTessellation{};
  PipeParams pp;
  pp.segment_length_m = l;
  pp.max_segments_per_step = 4;
  for (std::uint32_t op = 0; op < ops; ++op) {
    const VertexId v = any_vertex();
    REQUIRE(v.is_valid());
    const float radius = l * (1.5f + 3.0f * rng.unit());
    switch (rng.below(11) / 2) {  // each tool 2 draws in 11, pipes (5) one
      case 0: {  // a drag of a few steps, cleaned up each step, tessellated at the end
        auto sel =
            select_for_drag(s.mesh, v, radius,
                            rng.below(2) ? DistanceMetric::euclidean : DistanceMetric::horizontal);
        REQUIRE(sel.ok());
        const glm::vec3 d = signed_vec();
        const std::uint32_t steps = 1 + rng.below(4);
        for (std::uint32_t k = 1; k <= steps; ++k)
          REQUIRE(drag_to(s.mesh, *sel, d * (l * static_cast<float>(k)), drag_step_cleanup()).ok());
        if (remesh) (void)tessellate(s.mesh, sel->vertices);
        break;
      }
      case 1:
        REQUIRE(sculpt(s.mesh, v, radius, l * 0.4f * signed_unit(), remesh_region).ok());
        break;
      case 2:
        REQUIRE(raise_landscape(s.mesh, v, radius, l * 0.4f * signed_unit(), remesh_region).ok());
        break;
      case 3: {
        const glm::vec4 rgba{rng.unit(), rng.unit(), rng.unit(), rng.unit()};
        const float strength = rng.unit();
        REQUIRE(paint(s.mesh, v, radius, rgba, strength).ok());
        break;
      }
      case 4: {
        auto sel = select_for_drag(s.mesh, v, radius);
        REQUIRE(sel.ok());
        REQUIRE(drag_landscape_to(s.mesh, *sel, l * signed_unit(), drag_step_cleanup()).ok());
        break;
      }
      default: {  // a pipe stroke from somewhere around the sphere
        const glm::vec3 start = 0.5f * signed_vec();
        auto end = begin_stroke(s.pipes, start, l * (0.2f + 0.6f * rng.unit()), {1, 0, 0, 1}, pp);
        REQUIRE(end.ok());
        const glm::vec3 target = start + 0.3f * signed_vec();
        REQUIRE(extend_pipe(s.pipes, s.mesh, *end, target, pp).ok());
        break;
      }
    }
    if (interleave) {
      (void)state_hash(s.mesh);
      (void)update_normals(s.mesh, cursor);
      if (op % 97 == 0) {
        auto restored = deserialize(serialize(s.mesh));
        REQUIRE(restored.ok());
        s.mesh = std::move(restored.value());
        cursor = ChangeCursor{};  // a cursor belongs to one mesh's journal
      }
    }
    if (check_valid && (op % 2000 == 1999 || op + 1 == ops)) {
      const auto report = validate(s.mesh);
      REQUIRE_MESSAGE(report.ok(), "after op " << op << ": " << report.text());
    }
  }
}

std::uint32_t session_ops() {
  if (const char* env = std::getenv("IMC_MESH_FUZZ_OPS"))
    return static_cast<std::uint32_t>(std::strtoul(env, nullptr, 10));
  return 20000;
}

}  // namespace

TEST_CASE("modelling: tens of thousands of seeded random tool operations keep the mesh valid") {
  Session a{sphere(), {}};
  run_session(a, 42, session_ops(), false, true);
  CHECK(state_hash(a.mesh) == full_state_hash(a.mesh));
  CHECK(a.mesh.face_count() > 980);
}

TEST_CASE("modelling: the same operations give the same bits, batched or interleaved with reads") {
  const std::uint32_t ops = 1500;
  Session a{sphere(), {}}, b{sphere(), {}}, c{sphere(), {}};
  run_session(a, 7, ops, false, false);
  run_session(b, 7, ops, false, false);
  run_session(c, 7, ops, true, false);
  CHECK(full_state_hash(a.mesh) == full_state_hash(b.mesh));
  CHECK(serialize(a.mesh) == serialize(c.mesh));
  CHECK(a.pipes == b.pipes);
  CHECK(a.pipes == c.pipes);
  // c's normals were updated incrementally after every operation: equal to a full pass.
  Mesh full = c.mesh;
  compute_normals(full);
  std::uint32_t differ = 0;
  for (std::uint32_t i = 0; i < full.halfedge_slots(); ++i)
    if (full.is_live(HalfEdgeId(i)))
      differ += full.normal(HalfEdgeId(i)) != c.mesh.normal(HalfEdgeId(i));
  CHECK(differ == 0);
  Session d{sphere(), {}};
  run_session(d, 8, 200, false, false);
  CHECK(full_state_hash(d.mesh) != full_state_hash(a.mesh));
}

TEST_CASE("modelling: golden hash of a fixed tool script") {
  Session s{sphere(), {}};
  run_session(s, 2024, 1000, false, true, false);
  CHECK(s.mesh.vertex_count() == 2773);
  CHECK(full_state_hash(s.mesh) == 0x2b97731e312d7391ull);
}
