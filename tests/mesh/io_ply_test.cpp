// PLY reader/writer: ascii and binary (both byte orders), property mapping, skipping of
// unknown elements/properties by type, one test per malformed class with its exact
// message, and bit-exact round trips.
#include "mesh/io_ply.h"

#include <doctest/doctest.h>
#include <glm/glm.hpp>

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

using namespace imc::mesh;

namespace {

std::string error_of(const std::string& bytes, const char* name = "bunny.ply") {
  imc::base::Result<MeshData> r = parse_ply(bytes, name);
  REQUIRE_FALSE(r.ok());
  return r.error().message();
}

const std::string kAsciiHead =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
    "z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kAsciiVertices = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";

// Little/big-endian byte writer for hand-made binary bodies.
struct Bytes {
  std::string s;
  bool big = false;
  void put(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) s += static_cast<char>(b[big ? n - 1 - k : k]);
  }
  template <class T>
  Bytes& operator<<(T v) {
    put(&v, sizeof v);  // the test host is little-endian (x86-64)
    return *this;
  }
};

// A binary file with uchar colours, an unknown float property, a skipped list, an
// extra "edge" element and "vertex_index" faces with int counts.
std::string binary_file(bool big) {
  std::string head =
      std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\ncomment made by a test\nobj_info none\n"
      "element vertex 4\nproperty double x\nproperty float y\nproperty float z\n"
      "property float confidence\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property list uchar short neighbours\nproperty float u\nproperty float v\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
      "element face 1\nproperty uchar flags\nproperty list int uint vertex_index\nend_header\n";
  Bytes b;
  b.big = big;
  b.s = head;
  for (int i = 0; i < 4; ++i) {
    b << static_cast<double>(i == 1 ? 0.1 : 0.0) << static_cast<float>(i == 2)
      << static_cast<float>(i == 3 ? -2.5f : 0.0f) << 0.75f << static_cast<std::uint8_t>(255)
      << static_cast<std::uint8_t>(i * 50) << static_cast<std::uint8_t>(0);
    b << static_cast<std::uint8_t>(2) << static_cast<std::int16_t>(1)
      << static_cast<std::int16_t>(-2);
    b << static_cast<float>(i) * 0.5f << 0.125f;
  }
  b << static_cast<std::int32_t>(0) << static_cast<std::int32_t>(1);
  b << static_cast<std::uint8_t>(7) << static_cast<std::int32_t>(4) << std::uint32_t{0}
    << std::uint32_t{1} << std::uint32_t{2} << std::uint32_t{3};
  return b.s;
}

}  // namespace

TEST_CASE("PLY ascii: the thesis cube (24 vertices with normals, quads)") {
  imc::base::Result<MeshData> r = read_mesh_data(IMC_SOURCE_DIR "/tests/mesh/data/cube.ply");
  REQUIRE_MESSAGE(r.ok(), r.error());
  CHECK(r->positions.size() == 24);
  CHECK(r->triangle_count() == 12);
  CHECK(r->normals.size() == 24);
  CHECK(r->normals[8] == glm::vec3(1, 0, 0));
  CHECK(r->positions[23] == glm::vec3(-1, 1, 1));
  CHECK(r->triangles[0] == 0);
  CHECK(r->triangles[5] == 3);
  CHECK(r->triangle_sources[0] == 38);  // line of "4 0 1 2 3"
  CHECK(r->sources_are_lines);
}

TEST_CASE("PLY binary: both byte orders, colours /255, uv, skipped properties and elements") {
  for (const bool big : {false, true}) {
    CAPTURE(big);
    imc::base::Result<MeshData> r = parse_ply(binary_file(big), "bin.ply");
    REQUIRE_MESSAGE(r.ok(), r.error());
    REQUIRE(r->positions.size() == 4);
    CHECK(r->positions[1] == glm::vec3(static_cast<float>(0.1), 0, 0));
    CHECK(r->positions[3] == glm::vec3(0, 0, -2.5f));
    REQUIRE(r->colors.size() == 4);
    CHECK(r->colors[2] == glm::vec4(1.0f, static_cast<float>(100 / 255.0), 0.0f, 1.0f));
    REQUIRE(r->uvs.size() == 4);
    CHECK(r->uvs[3] == glm::vec2(1.5f, 0.125f));
    CHECK(r->normals.empty());
    CHECK(r->triangles == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
    CHECK(r->triangle_sources == std::vector<std::uint32_t>{0, 0});
    CHECK_FALSE(r->sources_are_lines);
    CHECK(r->warnings.empty());
  }
}

TEST_CASE("PLY ascii malformed: a face list shorter than its count") {
  std::string text = kAsciiHead + kAsciiVertices + "3 0 1 2\n3 0 2\n";
  CHECK(error_of(text) == "bunny.ply:15: expected 3 vertex indices, got 2");
}

TEST_CASE("PLY ascii malformed: vertex lines with too few, too many or bad values") {
  CHECK(error_of(kAsciiHead + "0 0 0\n1 0\n") ==
        "bunny.ply:11: vertex 1: expected more values, got 2");
  CHECK(error_of(kAsciiHead + "0 0 0\n1 0 0 7\n") ==
        "bunny.ply:11: vertex 1: 1 unexpected extra values");
  CHECK(error_of(kAsciiHead + "0 0 0\n1 0 z\n") == "bunny.ply:11: 'z' is not a valid float");
  CHECK(error_of(kAsciiHead + "0 0 0\n1 0 inf\n") ==
        "bunny.ply:11: vertex 1: coordinate is not finite");
}

TEST_CASE("PLY ascii malformed: the file ends before all elements") {
  CHECK(error_of(kAsciiHead + kAsciiVertices + "3 0 1 2\n") ==
        "bunny.ply:14: file ends before face 1 of 2");
}

TEST_CASE("PLY malformed: face index out of range, too few or too many corners, bad counts") {
  CHECK(error_of(kAsciiHead + kAsciiVertices + "3 0 1 2\n3 0 2 9\n") ==
        "bunny.ply:15: face index 9 out of range (4 vertices)");
  CHECK(error_of(kAsciiHead + kAsciiVertices + "3 0 1 2\n2 0 2\n") ==
        "bunny.ply:15: expected at least 3 vertex indices, got 2");
  CHECK(error_of(kAsciiHead + kAsciiVertices + "3 0 1 2\n300 0 2\n") ==
        "bunny.ply:15: value 300 out of range for uchar");
  std::string big_count = kAsciiHead;
  big_count.replace(big_count.find("list uchar int"), 14, "list int int");
  CHECK(error_of(big_count + kAsciiVertices + "3 0 1 2\n5000 0 2\n") ==
        "bunny.ply:15: face 1 has 5000 vertices, more than 1024");
  CHECK(error_of(big_count + kAsciiVertices + "3 0 1 2\n-1 0 2\n") ==
        "bunny.ply:15: face 1: negative list length");
}

TEST_CASE("PLY malformed: float face indices must be whole numbers") {
  std::string text = kAsciiHead;
  text.replace(text.find("list uchar int"), 14, "list uchar float");
  CHECK(error_of(text + kAsciiVertices + "3 0 1 2\n3 0 2 1.5\n") ==
        "bunny.ply:15: face index 1.5 is not an integer");
  CHECK(parse_ply(text + kAsciiVertices + "3 0 1 2\n3 0 2 3\n", "f.ply").ok());
}

TEST_CASE("PLY binary malformed: truncated inside a vertex names the byte offset") {
  const std::string full = binary_file(false);
  const std::size_t header = full.find("end_header\n") + 11;
  // Vertex records are 8+4+4+4+3+1+4+4+4 = 36 bytes; cut 10 bytes into vertex 2.
  const std::string cut = full.substr(0, header + 2 * 36 + 10);
  CHECK(error_of(cut, "broken.ply") == "broken.ply at offset " +
                                           std::to_string(header + 2 * 36 + 8) +
                                           ": file ends inside vertex 2 of 4");
  // Cut inside the face's index list.
  const std::string cut_list = full.substr(0, full.size() - 3);
  CHECK(error_of(cut_list, "broken.ply") == "broken.ply at offset " +
                                                std::to_string(full.size() - 3) +
                                                ": file ends inside face 0 of 1");
}

TEST_CASE("PLY binary malformed: face index out of range names the list's byte offset") {
  std::string bytes = binary_file(false);
  bytes[bytes.size() - 4] = 9;  // last index 3 -> 9
  const std::size_t list_at = bytes.size() - 4 * 4 - 4;
  CHECK(error_of(bytes, "b.ply") ==
        "b.ply at offset " + std::to_string(list_at) + ": face index 9 out of range (4 vertices)");
}

TEST_CASE("PLY header malformed: each class has its own message") {
  CHECK(error_of("plx\n") == "bunny.ply:1: not a PLY file (expected 'ply')");
  CHECK(error_of("ply\nformat ascii 1.0\nelement vertex 1\n") ==
        "bunny.ply: header has no end_header line");
  CHECK(error_of("ply\nformat utf8 1.0\n") == "bunny.ply:2: unknown format 'utf8'");
  CHECK(error_of("ply\nformat ascii 2.0\n") == "bunny.ply:2: unsupported version '2.0'");
  CHECK(error_of("ply\nformat ascii 1.0\nproperty float x\n") ==
        "bunny.ply:3: property before any element");
  CHECK(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n") ==
        "bunny.ply:4: malformed property line 'property real x'");
  CHECK(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\n") ==
        "bunny.ply:4: malformed property line 'property list float int x'");
  CHECK(error_of("ply\nformat ascii 1.0\nelement vertex -3\n") ==
        "bunny.ply:3: element count '-3' is not a count");
  CHECK(error_of("ply\nformat ascii 1.0\nelemnt vertex 3\n") ==
        "bunny.ply:3: unknown header keyword 'elemnt'");
  CHECK(error_of("ply\nelement vertex 0\nend_header\n") ==
        "bunny.ply:3: end_header before a format line");
  CHECK(error_of("ply\nformat ascii 1.0\nelement face 0\nend_header\n") ==
        "bunny.ply: no 'vertex' element");
  CHECK(error_of("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float "
                 "y\nend_header\n") == "bunny.ply: element vertex has no property 'z'");
  CHECK(error_of("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float "
                 "y\nproperty float z\n"
                 "element face 1\nproperty int a\nend_header\n5\n") ==
        "bunny.ply: element face has no list 'vertex_indices'");
}

TEST_CASE("PLY: a huge declared count does not allocate; it fails where the data ends") {
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty "
      "float y\n"
      "property float z\nend_header\n";
  CHECK(error_of(head + std::string(20, '\0')) == "bunny.ply at offset " +
                                                      std::to_string(head.size() + 20) +
                                                      ": file ends inside vertex 1 of 4000000000");
}

TEST_CASE("PLY round trip: ascii and binary keep positions, uvs and float colours bit-exact") {
  MeshData d;
  std::uint32_t state = 99;
  for (int i = 0; i < 2000; ++i) {
    auto f = [&] {
      state = state * 1664525u + 1013904223u;
      return std::bit_cast<float>(state & 0xBFFFFFFFu);  // finite, every magnitude
    };
    d.positions.emplace_back(f(), f(), f());
    d.uvs.emplace_back(f(), f());
    d.colors.emplace_back(i / 2000.0f, 0.3f, 1.0f / 3.0f, i % 2 ? 1.0f : 0.5f);
  }
  for (std::uint32_t i = 0; i + 2 < 2000; ++i)
    d.triangles.insert(d.triangles.end(), {i, i + 2, i + 1});
  for (const PlyEncoding enc : {PlyEncoding::ascii, PlyEncoding::binary_little_endian}) {
    CAPTURE(static_cast<int>(enc));
    const std::string bytes = write_ply(d, {enc, false});
    imc::base::Result<MeshData> back = parse_ply(bytes, "round.ply");
    REQUIRE_MESSAGE(back.ok(), back.error());
    REQUIRE(back->positions.size() == d.positions.size());
    CHECK(std::memcmp(back->positions.data(), d.positions.data(),
                      d.positions.size() * sizeof(glm::vec3)) == 0);
    CHECK(std::memcmp(back->uvs.data(), d.uvs.data(), d.uvs.size() * sizeof(glm::vec2)) == 0);
    CHECK(back->colors == d.colors);
    CHECK(back->triangles == d.triangles);
    CHECK(write_ply(*back, {enc, false}) == bytes);
  }
  // uchar colours: rounded to the nearest 1/255.
  imc::base::Result<MeshData> back =
      parse_ply(write_ply(d, {PlyEncoding::binary_little_endian, true}), "u8.ply");
  REQUIRE(back.ok());
  CHECK(back->colors[1000] ==
        glm::vec4(static_cast<float>(128 / 255.0), static_cast<float>(77 / 255.0),
                  static_cast<float>(85 / 255.0), static_cast<float>(128 / 255.0)));
}

namespace {
// An ascii PLY of the L-shaped hexagon (a fan from its first corner would leave the
// polygon), with the face element before or after the vertex element.
std::string l_hexagon(bool faces_first) {
  const std::string vertex_head =
      "element vertex 6\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face_head = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string vertices = "2 1 0\n1 1 0\n1 2 0\n0 2 0\n0 0 0\n2 0 0\n";
  const std::string face = "6 0 1 2 3 4 5\n";
  return "ply\nformat ascii 1.0\n" +
         (faces_first ? face_head + vertex_head : vertex_head + face_head) + "end_header\n" +
         (faces_first ? face + vertices : vertices + face);
}

double area_z(const MeshData& d) {
  double sum = 0.0;
  for (std::size_t t = 0; t + 2 < d.triangles.size(); t += 3) {
    const glm::vec3 a = d.positions[d.triangles[t]], b = d.positions[d.triangles[t + 1]],
                    c = d.positions[d.triangles[t + 2]];
    const double z = 0.5 * glm::cross(b - a, c - a).z;
    CHECK(z > 0.0);  // every triangle keeps the polygon's (counter-clockwise) orientation
    sum += z;
  }
  return sum;
}
}  // namespace

TEST_CASE("PLY: polygons are ear-clipped like OBJ's, also when faces come before the vertices") {
  imc::base::Result<MeshData> r = parse_ply(l_hexagon(false), "l.ply");
  REQUIRE_MESSAGE(r.ok(), r.error());
  REQUIRE(r->triangles.size() == 12);
  CHECK(area_z(*r) == doctest::Approx(3.0));  // the L's area: no triangle outside, none overlapping
  CHECK(r->triangle_sources == std::vector<std::uint32_t>(4, r->triangle_sources.front()));
  imc::base::Result<MeshData> late = parse_ply(l_hexagon(true), "late.ply");
  REQUIRE_MESSAGE(late.ok(), late.error());
  CHECK(late->triangles == r->triangles);
  // A convex quad still gives the fan from its first corner (goldens of quad meshes keep).
  imc::base::Result<MeshData> quad = parse_ply(
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 "
      "1 0\n4 0 1 2 3\n",
      "quad.ply");
  REQUIRE(quad.ok());
  CHECK(quad->triangles == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
}

TEST_CASE("PLY malformed: a polygon that cannot be triangulated names its face") {
  CHECK(
      error_of(kAsciiHead + "0 0 0\n1 0 0\n2 0 0\n3 0 0\n" + "3 0 1 3\n4 0 1 2 3\n", "flat.ply") ==
      "flat.ply:15: face 1 with 4 corners cannot be triangulated: degenerate (zero area)");
  std::string late = l_hexagon(true);
  late.replace(late.find("6 0 1 2 3 4 5"), 13, "6 0 1 0 3 4 5");
  CHECK(error_of(late, "late.ply") ==
        "late.ply:10: face 0 with 6 corners cannot be triangulated: self-intersecting (corners 1 "
        "and 3 coincide)");
}
