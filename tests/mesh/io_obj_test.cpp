// OBJ reader/writer: every index form, polygon triangulation (ear clipping), tolerated statements,
// one test per malformed-file class with its exact message, and bit-exact round trips.
#include "mesh/io_obj.h"

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "mesh/import.h"

using namespace imc::mesh;

namespace {

std::string error_of(const std::string& text, const char* name = "cube.obj") {
  imc::base::Result<MeshData> r = parse_obj(text, name);
  REQUIRE_FALSE(r.ok());
  return r.error().message();
}

const char* kFourVertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";

// Deterministic float values over many magnitudes, including -0 and subnormals.
float test_float(std::uint32_t& state) {
  state = state * 1664525u + 1013904223u;
  std::uint32_t bits = state;
  const std::uint32_t exponent = (bits >> 23) & 0xFFu;
  if (exponent == 0xFFu) bits &= ~(1u << 30);  // no inf/NaN
  return std::bit_cast<float>(bits);
}

}  // namespace

TEST_CASE(
    "OBJ: the thesis cube (quads, normals, mtllib/usemtl/s) parses to 8 vertices, 12 triangles") {
  imc::base::Result<MeshData> r = read_mesh_data(IMC_SOURCE_DIR "/tests/mesh/data/cube.obj");
  REQUIRE_MESSAGE(r.ok(), r.error());
  CHECK(r->positions.size() == 8);
  CHECK(r->triangle_count() == 12);
  CHECK(r->normals.size() == 8);
  CHECK(r->normals[0] == glm::vec3(-0.0f, -1.0f, 0.0f));
  CHECK(r->uvs.empty());
  CHECK(r->colors.empty());
  CHECK(r->warnings.empty());
  CHECK(r->triangle_sources[0] == 20);  // both triangles of "f 1//1 2//1 3//1 4//1"
  CHECK(r->triangle_sources[1] == 20);
  CHECK(r->vertex_sources[0] == 4);
}

TEST_CASE("OBJ: index forms v, v/vt, v//vn, v/vt/vn and negative indices") {
  const std::string text = std::string(kFourVertices) +
                           "vt 0.5 0.25\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                           "f 1 2 3\n"
                           "f 1/1 3/3 4/2\n"
                           "f 1//1 4//1 2//1\n"
                           "f -3/-3/-1 -1/-2/-1 -2/-1/-1\n";
  imc::base::Result<MeshData> r = parse_obj(text, "forms.obj");
  REQUIRE_MESSAGE(r.ok(), r.error());
  const std::vector<std::uint32_t> expected = {0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};
  CHECK(r->triangles == expected);
  REQUIRE(r->uvs.size() == 4);
  CHECK(r->uvs[0] == glm::vec2(0.5f, 0.25f));  // first corner naming vertex 1 wins
  CHECK(r->uvs[2] == glm::vec2(0.0f, 1.0f));
  CHECK(r->uvs[3] == glm::vec2(1.0f, 0.0f));
  CHECK(r->uvs[1] == glm::vec2(0.5f, 0.25f));  // from the negative-index face (vt -3 = 1)
  REQUIRE(r->normals.size() == 4);
  CHECK(r->normals[3] == glm::vec3(0, 0, 1));
}

TEST_CASE("OBJ: a convex polygon gives the fan from its first corner") {
  imc::base::Result<MeshData> r =
      parse_obj("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n", "pentagon.obj");
  REQUIRE(r.ok());
  const std::vector<std::uint32_t> expected = {0, 1, 2, 0, 2, 3, 0, 3, 4};
  CHECK(r->triangles == expected);
  CHECK(r->triangle_sources == std::vector<std::uint32_t>{6, 6, 6});
}

namespace {

// A polygon in the plane through `origin` spanned by u and w (so it is tilted in 3D
// and the parser has to find its plane), as OBJ text with one face.
std::string polygon_obj(const std::vector<glm::vec2>& pts, glm::vec3 origin, glm::vec3 u,
                        glm::vec3 w) {
  std::string text;
  for (const glm::vec2 p : pts) {
    const glm::vec3 q = origin + p.x * u + p.y * w;
    char line[96];
    std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", static_cast<double>(q.x),
                  static_cast<double>(q.y), static_cast<double>(q.z));
    text.append(line);
  }
  text.append("f");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    text.append(" ");
    text.append(std::to_string(i + 1));
  }
  text.append("\n");
  return text;
}

double signed_area(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

// Inside or on the boundary (within eps) of the polygon.
bool inside(const std::vector<glm::vec2>& poly, glm::dvec2 p, double eps = 1e-9) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const glm::dvec2 a(poly[i]), b(poly[j]);
    // On the edge a-b?
    const glm::dvec2 ab = b - a, ap = p - a;
    const double t = glm::dot(ap, ab) / glm::dot(ab, ab);
    if (t >= 0.0 && t <= 1.0 && glm::length(ap - t * ab) <= eps) return true;
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

// The triangles cover exactly the polygon: n - 2 of them, each with the polygon's
// orientation, areas summing to the polygon's, and no part of any outside it
// (centroid and edge midpoints inside; with the area sum, nothing overlaps).
void check_triangulation(const std::vector<glm::vec2>& pts) {
  const glm::vec3 origin(0.3f, -0.2f, 0.5f), u(0.8f, 0.0f, 0.6f),
      w(0.0f, 1.0f, 0.0f);  // orthonormal
  imc::base::Result<MeshData> r = parse_obj(polygon_obj(pts, origin, u, w), "poly.obj");
  REQUIRE_MESSAGE(r.ok(), r.error());
  REQUIRE(r->triangles.size() == 3 * (pts.size() - 2));
  CHECK(r->triangle_sources ==
        std::vector<std::uint32_t>(pts.size() - 2, static_cast<std::uint32_t>(pts.size() + 1)));
  double poly_area = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    poly_area += signed_area({0, 0}, glm::dvec2(pts[i]), glm::dvec2(pts[(i + 1) % pts.size()]));
  }
  double sum = 0.0;
  for (std::size_t t = 0; t < r->triangles.size(); t += 3) {
    const glm::dvec2 a(pts[r->triangles[t]]), b(pts[r->triangles[t + 1]]),
        c(pts[r->triangles[t + 2]]);
    const double area = signed_area(a, b, c);
    CHECK(area > 0.0);
    sum += area;
    CHECK(inside(pts, (a + b + c) / 3.0));
    CHECK(inside(pts, (a + b) * 0.5));
    CHECK(inside(pts, (b + c) * 0.5));
    CHECK(inside(pts, (c + a) * 0.5));
  }
  CHECK(sum == doctest::Approx(poly_area).epsilon(1e-12));
}

}  // namespace

TEST_CASE("OBJ: concave polygons are ear-clipped in their plane - L-shaped hexagon and star") {
  // The L starts at a corner that does not see the whole polygon: a fan from it
  // would put the triangle (2,1)-(1,2)-(0,2) half outside.
  check_triangulation({{2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}});
  // Five-pointed star starting at an inner corner: every fan triangle from there that
  // spans a point crosses the outside.
  std::vector<glm::vec2> star;
  for (int k = 0; k < 10; ++k) {
    const double a = 3.14159265358979323846 * (0.5 + 0.2 * (k + 1));
    const double rad = k % 2 == 0 ? 0.4 : 1.0;
    star.emplace_back(static_cast<float>(rad * std::cos(a)), static_cast<float>(rad * std::sin(a)));
  }
  check_triangulation(star);
  // Clockwise input is triangulated with its own orientation kept.
  imc::base::Result<MeshData> cw =
      parse_obj("v 0 0 0\nv 0 2 0\nv 1 2 0\nv 1 1 0\nv 2 1 0\nv 2 0 0\nf 1 2 3 4 5 6\n", "cw.obj");
  REQUIRE(cw.ok());
  REQUIRE(cw->triangles.size() == 12);
  for (std::size_t t = 0; t < 12; t += 3) {
    const glm::vec3 a = cw->positions[cw->triangles[t]], b = cw->positions[cw->triangles[t + 1]],
                    c = cw->positions[cw->triangles[t + 2]];
    CHECK(glm::cross(b - a, c - a).z < 0.0f);  // clockwise seen from +z, like the input
  }
}

TEST_CASE("OBJ: polygons that cannot be triangulated are errors naming file and line") {
  CHECK(error_of("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\n", "flat.obj") ==
        "flat.obj:5: face with 4 corners cannot be triangulated: degenerate (zero area)");
  CHECK(error_of("v 0 0 0\nv 2 2 0\nv 2 0 0\nv 0 1 0\n# bow tie\nf 1 2 3 4\n", "bowtie.obj") ==
        "bowtie.obj:6: face with 4 corners cannot be triangulated: self-intersecting (edges 1-2 "
        "and 3-4 meet)");
  CHECK(error_of("v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 1 1 0\nf 1 2 3 4 5 2\n", "twice.obj") ==
        "twice.obj:6: face with 6 corners cannot be triangulated: self-intersecting (corners 2 and "
        "6 coincide)");
  CHECK(error_of("v 0 0 0\nv 1 0 0\nf 1 2 2 1\n", "two.obj") ==
        "two.obj:3: face with 4 corners cannot be triangulated: degenerate (fewer than 3 distinct "
        "corners)");
  // A corner repeated next to itself is dropped, not an error.
  imc::base::Result<MeshData> r =
      parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 2 3 4\n", "rep.obj");
  REQUIRE_MESSAGE(r.ok(), r.error());
  CHECK(r->triangles == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
}

TEST_CASE("OBJ: vertex colours (v x y z r g b [a]), comments, CRLF and tolerated statements") {
  const std::string text =
      "# comment\r\no thing\r\ng group\r\nmtllib a.mtl\r\nusemtl red\r\ns 1\r\n"
      "v 0 0 0 1 0 0\r\nv 1 0 0 0 1 0 0.5\r\nv 0 1 0   # trailing comment\r\nv 0 0 1 1.0\r\n"
      "l 1 2\r\np 3\r\nf 1 2 3\r\nf 1 3 4\r\ncurv 0 1 2\r\n";
  imc::base::Result<MeshData> r = parse_obj(text, "colors.obj");
  REQUIRE_MESSAGE(r.ok(), r.error());
  REQUIRE(r->colors.size() == 4);
  CHECK(r->colors[0] == glm::vec4(1, 0, 0, 1));
  CHECK(r->colors[1] == glm::vec4(0, 1, 0, 0.5f));
  CHECK(r->colors[2] == Mesh::kDefaultColor);
  CHECK(r->colors[3] == Mesh::kDefaultColor);  // 4 numbers: homogeneous w, ignored
  REQUIRE(r->warnings.size() == 1);
  CHECK(r->warnings[0] == "colors.obj:15: unsupported statement 'curv' ignored");
}

TEST_CASE("OBJ malformed: face index out of range names line and vertex count") {
  std::string text;
  for (int i = 0; i < 8; ++i) text += "v " + std::to_string(i) + " 0 0\n";
  text += "# faces\nf 1 2 3\nf 1 3 9\n";
  CHECK(error_of(text) == "cube.obj:11: face index 9 out of range (8 vertices)");
}

TEST_CASE("OBJ malformed: index 0, negative beyond the start, not an integer") {
  CHECK(error_of(std::string(kFourVertices) + "f 0 1 2\n") ==
        "cube.obj:5: vertex index 0 is invalid (OBJ indices start at 1)");
  CHECK(error_of(std::string(kFourVertices) + "f -5 1 2\n") ==
        "cube.obj:5: vertex index -5 out of range (4 vertices so far)");
  CHECK(error_of(std::string(kFourVertices) + "f 1 2 x\n") ==
        "cube.obj:5: vertex index 'x' is not an integer");
  CHECK(error_of(std::string(kFourVertices) + "f 1 2 3.5\n") ==
        "cube.obj:5: vertex index '3.5' is not an integer");
}

TEST_CASE("OBJ malformed: texture and normal indices out of range") {
  CHECK(error_of(std::string(kFourVertices) + "vt 0 0\nf 1/1 2/2 3/1\n") ==
        "cube.obj:6: texture coordinate index 2 out of range (1 texture coordinates)");
  CHECK(error_of(std::string(kFourVertices) + "f 1//1 2//1 3//1\n") ==
        "cube.obj:5: normal index 1 out of range (0 normals)");
  CHECK(error_of(std::string(kFourVertices) + "f 1/-1 2 3\n") ==
        "cube.obj:5: texture coordinate index -1 out of range (0 texture coordinates so far)");
}

TEST_CASE("OBJ malformed: face with fewer than 3 corners, bad corner syntax") {
  CHECK(error_of(std::string(kFourVertices) + "f 1 2\n") ==
        "cube.obj:5: face needs at least 3 vertices, got 2");
  CHECK(error_of(std::string(kFourVertices) + "f 1/1/1/1 2 3\n") ==
        "cube.obj:5: face corner '1/1/1/1' has more than 3 parts");
  CHECK(error_of(std::string(kFourVertices) + "f 1/ 2 3\n") ==
        "cube.obj:5: face corner '1/' has an empty texture index");
}

TEST_CASE("OBJ malformed: vertex lines with bad numbers or counts") {
  CHECK(error_of("v 1 2\n") == "cube.obj:1: expected 3, 4, 6 or 7 numbers after 'v', got 2");
  CHECK(error_of("v 1 2 3 4 5\n") == "cube.obj:1: expected 3, 4, 6 or 7 numbers after 'v', got 5");
  CHECK(error_of("v 1 2,5 3\n") == "cube.obj:1: vertex coordinate 2 is not a number: '2,5'");
  CHECK(error_of("v 0 0 0\nv 1 nan 3\n") == "cube.obj:2: vertex coordinate 2 is not finite");
  CHECK(error_of("v 0 0 0\nv 1e39 0 3\n") ==
        "cube.obj:2: vertex coordinate 1 is not a number: '1e39'");
  CHECK(error_of("vt\n") == "cube.obj:1: expected 1 to 3 numbers after 'vt', got 0");
  CHECK(error_of("vn 1 0\n") == "cube.obj:1: expected 3 numbers after 'vn', got 2");
  CHECK(error_of("vn 1 0 q\n") == "cube.obj:1: vn value 3 is not a number: 'q'");
}

TEST_CASE("OBJ malformed: binary data") {
  CHECK(error_of(std::string("v 0 0 0\nv 1\0 0 0\n", 17)) ==
        "cube.obj:2: NUL byte in text (binary file?)");
}

TEST_CASE("OBJ round trip: positions, colours (with alpha) and uvs keep their exact bits") {
  MeshData d;
  std::uint32_t state = 12345;
  for (int i = 0; i < 3000; ++i) {
    d.positions.emplace_back(test_float(state), test_float(state), test_float(state));
    d.colors.emplace_back(i % 7 / 7.0f, 0.1f * (i % 11), 1.0f / (1 + i % 5),
                          i % 3 == 0 ? 0.25f : 1.0f);
    d.uvs.emplace_back(test_float(state), i * 0.001f);
  }
  d.positions[0] = glm::vec3(-0.0f, 1e-45f, -3.4028235e38f);
  for (std::uint32_t i = 0; i + 2 < 3000; ++i)
    d.triangles.insert(d.triangles.end(), {i, i + 1, i + 2});
  const std::string text = write_obj(d);
  imc::base::Result<MeshData> back = parse_obj(text, "round.obj");
  REQUIRE_MESSAGE(back.ok(), back.error());
  REQUIRE(back->positions.size() == d.positions.size());
  for (std::size_t i = 0; i < d.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      REQUIRE(std::bit_cast<std::uint32_t>(back->positions[i][k]) ==
              std::bit_cast<std::uint32_t>(d.positions[i][k]));
    }
    REQUIRE(back->colors[i] == d.colors[i]);
    REQUIRE(std::bit_cast<std::uint64_t>(back->uvs[i]) == std::bit_cast<std::uint64_t>(d.uvs[i]));
  }
  CHECK(back->triangles == d.triangles);
  CHECK(write_obj(*back) == text);
}
