// Colour-keeping quadric simplification (mesh/simplify.h) and the surface comparison
// it is judged by (mesh/surface_compare.h): face counts, validity, no flipped faces,
// sharp edges and borders kept, determinism (bytes and a golden hash), colour
// boundaries kept better than by the plain quadric, refused arguments.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "mesh/import.h"
#include "mesh/operations.h"
#include "mesh/primitives.h"
#include "mesh/simplify.h"
#include "mesh/state_hash.h"
#include "mesh/surface_compare.h"
#include "mesh/surface_projector.h"
#include "mesh/validate.h"
#include "tests/mesh/core_fixtures.h"

using namespace imc::mesh;

namespace {

Mesh primitive(Shape s, float edge_length) {
  TessellationParams p;
  p.edge_length = edge_length;
  auto m = make_primitive(s, 0.3f, glm::vec3(0.0f), p);
  REQUIRE(m.ok());
  return std::move(*m);
}

// Stripes 0.1 high across y, alternately dark green and yellow.
void paint_stripes(Mesh& m) {
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m.is_live(v)) continue;
    const int band = static_cast<int>(std::floor((m.position(v).y + 1.0f) / 0.1f));
    m.set_color(
        v, band % 2 ? glm::vec4(0.95f, 0.95f, 0.15f, 1.0f) : glm::vec4(0.1f, 0.45f, 0.1f, 1.0f));
  }
}

// Moves every vertex along its position by a fixed pseudo-random share in +-2%.
void roughen(Mesh& m) {
  std::uint32_t s = 12345;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m.is_live(v)) continue;
    s = s * 1664525u + 1013904223u;
    const float r = static_cast<float>(s >> 8) / 16777216.0f;  // [0, 1)
    m.set_position(v, m.position(v) * (1.0f + 0.04f * (r - 0.5f)));
  }
}

SimplifyStats simplify_to(Mesh& m, std::uint32_t faces, bool color = true) {
  SimplifyOptions o;
  o.target_faces = faces;
  o.use_color = color;
  auto st = simplify(m, o);
  REQUIRE(st.ok());
  return *st;
}

glm::dvec3 face_normal(const Mesh& m, FaceId f) {
  const auto v = m.face_vertices(f);
  const glm::dvec3 a(m.position(v[0])), b(m.position(v[1])), c(m.position(v[2]));
  return glm::cross(b - a, c - a);
}

// Output faces whose normal points away from the input's at the input point closest
// to the face's centroid, and faces of (nearly) zero area.
std::uint32_t flipped_or_degenerate(const Mesh& input, const Mesh& out) {
  const SurfaceProjector proj(input);
  std::uint32_t bad = 0;
  for (std::uint32_t i = 0; i < out.face_slots(); ++i) {
    const FaceId f(i);
    if (!out.is_live(f)) continue;
    const auto v = out.face_vertices(f);
    const glm::dvec3 centroid = (glm::dvec3(out.position(v[0])) + glm::dvec3(out.position(v[1])) +
                                 glm::dvec3(out.position(v[2]))) /
                                3.0;
    const auto t = proj.triangle(proj.closest(centroid).triangle);
    const glm::dvec3 n_in = glm::cross(t[1] - t[0], t[2] - t[0]);
    const glm::dvec3 n_out = face_normal(out, f);
    if (!(glm::dot(n_in, n_out) > 0.0) || !(glm::length(n_out) > 1e-12)) {
      ++bad;
      MESSAGE("face " << i << " centroid " << centroid.x << " " << centroid.y << " " << centroid.z
                      << " n_out " << n_out.x << " " << n_out.y << " " << n_out.z << " n_in "
                      << n_in.x << " " << n_in.y << " " << n_in.z);
    }
  }
  return bad;
}

std::string bytes_of(const Mesh& m, const std::string& name) {
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests" / "mesh_simplify";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  REQUIRE(write_mesh_file(m, path, FileFormat::ply_binary).ok());
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("simplify: a closed sphere reaches the face count (or one less), valid") {
  for (std::uint32_t target : {1000u, 999u, 100u, 4u}) {
    CAPTURE(target);
    Mesh m = primitive(Shape::sphere, 0.04f);
    const std::uint32_t before = m.face_count();
    const SimplifyStats st = simplify_to(m, target);
    CHECK(st.target_reached);
    CHECK(st.faces_before == before);
    CHECK(st.faces_after == m.face_count());
    CHECK(m.face_count() <= target);
    CHECK(m.face_count() + 1 >= target);
    CHECK(st.collapses == (before - m.face_count()) / 2);
    CHECK(validate(m).text() == "ok");
  }
}

TEST_CASE("simplify: no face of a rough sphere or a cylinder turns over or degenerates") {
  Mesh sphere = primitive(Shape::sphere, 0.02f);
  roughen(sphere);
  Mesh cylinder = primitive(Shape::cylinder, 0.02f);
  for (Mesh* input : {&sphere, &cylinder}) {
    for (bool color : {true, false}) {
      Mesh m = *input;
      CHECK(simplify_to(m, m.face_count() / 20, color).target_reached);
      CHECK(validate(m).text() == "ok");
      CHECK(flipped_or_degenerate(*input, m) == 0);
    }
  }
}

TEST_CASE("simplify: a cube keeps its 8 corners and 12 sharp edges, exactly") {
  Mesh input = primitive(Shape::cube, 0.05f);
  Mesh m = input;
  const SimplifyStats st = simplify_to(m, 60);
  CHECK(st.target_reached);
  CHECK(validate(m).text() == "ok");
  // Every sharp edge lies on a cube edge (two coordinates at +-0.3); their lengths sum
  // to the 12 edges' 12 * 0.6: no sharp edge lost, shortened or bent.
  double sharp_length = 0.0;
  std::uint32_t corners = 0;
  auto on_rim = [](float x) { return std::fabs(std::fabs(x) - 0.3f) < 1e-6f; };
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (!m.is_live(h) || !m.is_sharp(h)) continue;
    const glm::vec3 a = m.position(m.origin(h)), b = m.position(m.target(h));
    for (const glm::vec3& p : {a, b}) {
      const int rims = (on_rim(p.x) ? 1 : 0) + (on_rim(p.y) ? 1 : 0) + (on_rim(p.z) ? 1 : 0);
      CHECK(rims >= 2);
    }
    sharp_length += 0.5 * glm::length(glm::dvec3(b - a));  // both half-edges count
  }
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m.is_live(v)) continue;
    const glm::vec3 p = m.position(v);
    if (on_rim(p.x) && on_rim(p.y) && on_rim(p.z)) ++corners;
  }
  CHECK(corners == 8);
  CHECK(sharp_length == doctest::Approx(12 * 0.6).epsilon(1e-5));
  const SurfaceComparison cmp = compare_surfaces(input, m, 20000);
  CHECK(cmp.hausdorff < 1e-6);
}

TEST_CASE("simplify: a grid with a border keeps its outline and corners") {
  Mesh input = fixtures::grid(20, 0.1f);
  Mesh m = input;
  const SimplifyStats st = simplify_to(m, 100);
  CHECK(st.target_reached);
  CHECK(validate(m).text() == "ok");
  CHECK(m.border_loops().size() == 1);
  std::uint32_t corners = 0;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const VertexId v(i);
    if (!m.is_live(v)) continue;
    const glm::vec3 p = m.position(v);
    const bool x_end = p.x == 0.0f || p.x == 2.0f, z_end = p.z == 0.0f || p.z == 2.0f;
    if (x_end && z_end) ++corners;
    CHECK(p.y == 0.0f);
  }
  CHECK(corners == 4);
  CHECK(compare_surfaces(input, m, 20000).hausdorff < 1e-6);
}

TEST_CASE("simplify: deterministic, the same bytes twice and a golden hash") {
  Mesh a = primitive(Shape::sphere, 0.03f);
  roughen(a);
  paint_stripes(a);
  Mesh b = a;
  simplify_to(a, 500);
  simplify_to(b, 500);
  CHECK(bytes_of(a, "a.ply") == bytes_of(b, "b.ply"));
  CHECK(full_state_hash(a) == 17531243954528670765ull);
  Mesh plain = primitive(Shape::sphere, 0.03f);
  roughen(plain);
  paint_stripes(plain);
  simplify_to(plain, 500, false);
  CHECK(full_state_hash(plain) == 12745029066843879047ull);
}

TEST_CASE("simplify: colour quadrics keep colour stripes better than the plain quadric") {
  Mesh input = primitive(Shape::sphere, 0.01f);
  paint_stripes(input);
  Mesh colour = input, plain = input;
  const std::uint32_t target = input.face_count() / 10;
  simplify_to(colour, target, true);
  simplify_to(plain, target, false);
  REQUIRE(colour.face_count() == plain.face_count());
  const SurfaceComparison c = compare_surfaces(input, colour, 50000);
  const SurfaceComparison p = compare_surfaces(input, plain, 50000);
  MESSAGE("colour rms " << c.color_rms << " hausdorff " << c.hausdorff_of_diagonal << "; plain rms "
                        << p.color_rms << " hausdorff " << p.hausdorff_of_diagonal);
  CHECK(c.color_rms < 0.5 * p.color_rms);
  // The shape stays close all the same: within 1% of the bounding-box diagonal.
  CHECK(c.hausdorff_of_diagonal < 0.01);
  CHECK(p.hausdorff_of_diagonal < 0.01);
}

TEST_CASE("simplify: refused arguments name the problem and change nothing") {
  Mesh m = primitive(Shape::sphere, 0.1f);
  const std::uint64_t before = full_state_hash(m);
  SimplifyOptions o;
  o.target_faces = 0;
  auto r = simplify(m, o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "simplify: target of 0 faces (must be at least 1)");
  o.target_faces = m.face_count() + 1;
  r = simplify(m, o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "simplify: target of " + std::to_string(m.face_count() + 1) +
                                   " faces exceeds the mesh's " + std::to_string(m.face_count()));
  o.target_faces = 10;
  o.color_weight = 0.0;
  r = simplify(m, o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message() == "simplify: color_weight must be finite and > 0");
  CHECK(full_state_hash(m) == before);
}

TEST_CASE("surface compare: identical meshes are 0 apart; a moved copy by the move") {
  Mesh a = primitive(Shape::sphere, 0.05f);
  paint_stripes(a);
  const SurfaceComparison same = compare_surfaces(a, a, 5000);
  CHECK(same.hausdorff < 1e-12);
  CHECK(same.color_rms < 1e-12);
  CHECK(same.samples == a.vertex_count() + 5000);
  Mesh b = a;
  for (std::uint32_t i = 0; i < b.vertex_slots(); ++i)
    if (b.is_live(VertexId(i))) b.set_position(VertexId(i), b.position(VertexId(i)) * 1.1f);
  const SurfaceComparison moved = compare_surfaces(a, b, 5000);
  CHECK(moved.hausdorff == doctest::Approx(0.03).epsilon(0.01));
}

TEST_CASE("collapse: slide_sharp moves a sharp line's inner vertex along it, never its ends") {
  Mesh m = primitive(Shape::cube, 0.1f);
  auto sharp_at = [&](VertexId v) {
    std::uint32_t n = 0;
    m.for_each_outgoing(v, [&](HalfEdgeId g) { n += m.is_sharp(g) ? 1 : 0; });
    return n;
  };
  HalfEdgeId inner, corner;
  for (std::uint32_t i = 0; i < m.halfedge_slots() && !(inner.is_valid() && corner.is_valid());
       ++i) {
    const HalfEdgeId h(i);
    if (!m.is_live(h) || !m.is_sharp(h)) continue;
    const std::uint32_t n = sharp_at(m.origin(h));
    if (n == 2 && !inner.is_valid()) inner = h;
    if (n == 3 && !corner.is_valid()) corner = h;
  }
  REQUIRE(inner.is_valid());
  REQUIRE(corner.is_valid());
  CollapseOptions slide;
  slide.slide_sharp = true;
  const glm::vec3 b = m.position(m.target(inner));
  CHECK(can_collapse(m, inner, b) == OpStatus::sharp);  // the default refuses
  CHECK(can_collapse(m, inner, b, slide) == OpStatus::ok);
  CHECK(can_collapse(m, inner, b + glm::vec3(0.001f), slide) == OpStatus::sharp);
  CHECK(can_collapse(m, corner, m.position(m.target(corner)), slide) == OpStatus::sharp);
  REQUIRE(collapse_edge(m, inner, b, slide) == OpStatus::ok);
  CHECK(validate(m).text() == "ok");
}
