// IMC objects in PLY (mesh/ply_meta.h): each kind round trips bit for bit (mesh,
// exact colours, transform, pipe skeleton); what other readers see (uchar colours);
// plain files read as plain; every malformed IMC comment is refused naming its line.
#include "mesh/ply_meta.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "mesh/io_ply.h"
#include "mesh/pipes.h"
#include "mesh/primitives.h"

namespace imc::mesh {
namespace {

ObjectTransform odd_transform() {
  ObjectTransform t;
  t.position_m = {0.1f, 1.2345678f, -0.3f};
  const float n = std::sqrt(0.9f * 0.9f + 0.1f * 0.1f + 0.3f * 0.3f + 0.2f * 0.2f);
  t.rotation_wxyz = {0.9f / n, 0.1f / n, -0.3f / n, 0.2f / n};
  t.scale = 1.0f / 3.0f;
  return t;
}

// The vertex colours the uchar red green blue alpha give, as a reader without IMC's
// imc_c0..3 sees them (the properties renamed so parse_ply skips them).
std::vector<glm::vec4> uchar_colours(std::string bytes) {
  for (std::size_t at = bytes.find("imc_c"); at != std::string::npos; at = bytes.find("imc_c"))
    bytes.replace(at, 5, "oth_c");
  auto d = parse_ply(bytes, "other");
  REQUIRE(d.ok());
  return d.value().colors;
}

std::vector<glm::vec4> live_colours(const Mesh& m) {
  std::vector<glm::vec4> c;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i)
    if (!m.is_deleted(VertexId(i))) c.push_back(m.color(VertexId(i)));
  return c;
}

void check_same_mesh(const MeshData& got, const Mesh& m) {
  const MeshData want = mesh_to_data(m);
  CHECK(got.positions == want.positions);
  CHECK(got.triangles == want.triangles);
  CHECK(got.colors == live_colours(m));
}

TEST_CASE("IMC PLY: a painted blob round trips bit for bit, transform and all") {
  auto made = make_primitive(Shape::sphere, 0.3f, {0, 1.1f, -0.3f}, {});
  REQUIRE(made.ok());
  Mesh& m = made.value();
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i)  // colours no uchar can hold
    m.set_color(VertexId(i), {0.1f + 0.001f * float(i % 700), 0.2f, 0.7f / 3.0f, 1.0f});
  ImcObjectMeta meta;
  meta.kind = ObjectKind::blob;
  meta.transform = odd_transform();
  const std::string bytes = write_imc_ply(m, meta);
  auto r = read_imc_ply(bytes, "blob.ply");
  REQUIRE_MESSAGE(r.ok(), r.error().message());
  REQUIRE(r.value().meta.has_value());
  CHECK(*r.value().meta == meta);
  check_same_mesh(r.value().data, m);
  // Other readers get the standard uchar colours, rounded.
  const auto shown = uchar_colours(bytes);
  REQUIRE(shown.size() == r.value().data.colors.size());
  CHECK(shown[0].r == doctest::Approx(std::round(0.1f * 255) / 255));
  CHECK(shown[0].b == doctest::Approx(std::round(0.7f / 3.0f * 255) / 255));
  CHECK(bytes.find("property uchar red\nproperty uchar green\nproperty uchar blue\n"
                   "property uchar alpha\n") != std::string::npos);
  CHECK(bytes.find("comment IMC kind blob\n") != std::string::npos);
}

TEST_CASE("IMC PLY: a landscape keeps its four material weights; others see their colours") {
  auto made = make_landscape(2.0f, 2.0f, {0, 0, 0}, {});
  REQUIRE(made.ok());
  Mesh& m = made.value();
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i) {
    const float w = float(i % 5) / 4.0f;
    m.set_color(VertexId(i), {w, 1.0f - w, 0.0f, i % 7 == 0 ? 0.5f : 0.0f});
  }
  ImcObjectMeta meta;
  meta.kind = ObjectKind::landscape;
  const std::string bytes = write_imc_ply(m, meta);
  auto r = read_imc_ply(bytes, "land.ply");
  REQUIRE_MESSAGE(r.ok(), r.error().message());
  CHECK(r.value().meta->kind == ObjectKind::landscape);
  CHECK(r.value().meta->transform == ObjectTransform{});
  check_same_mesh(r.value().data, m);
  // Vertex 1: weights {0.25, 0.75, 0, 0} show as a quarter sand, three quarters grass.
  const glm::vec4 shown = uchar_colours(bytes)[1];
  const ImcPlyWriteOptions o;
  CHECK(shown.r ==
        doctest::Approx(0.25f * o.material_rgb[0].r + 0.75f * o.material_rgb[1].r).epsilon(0.004));
  CHECK(shown.a == 1.0f);
  CHECK(shown_colours(r.value())[1].r == doctest::Approx(shown.r).epsilon(0.004));  // unrounded
  CHECK(bytes.find("comment IMC colours weights\n") != std::string::npos);
}

TEST_CASE("IMC PLY: pipes keep their skeleton, ring ids as file vertex indices") {
  PipeSet set;
  Mesh m;
  const PipeParams params;
  const VertexId stray = m.add_vertex({9, 9, 9});  // deleted below: slot 0 becomes a hole
  auto end = start_pipe(set, {0, 1, 0}, 0.03f, {0.9f, 0.1f, 0.1f, 1}, params);
  REQUIRE(end.ok());
  REQUIRE(extend_pipe(set, m, end.value(), {0.4f, 1.1f, 0}, params).ok());
  REQUIRE(extend_pipe(set, m, end.value(), {0.5f, 1.3f, 0.1f}, params).ok());  // deletes a cap
  REQUIRE(extend_pipe(set, m, end.value(), {1.2f, 1.0f, 0.3f}, params).ok());
  auto second = start_pipe(set, {0, 1.5f, 0}, 0.02f, {0.1f, 0.2f, 0.9f, 1}, params);
  REQUIRE(second.ok());
  REQUIRE(extend_pipe(set, m, second.value(), {0, 1.5f, 0.3f}, params).ok());
  REQUIRE(set.pipes[0].centreline.size() > 16u);  // more than one points line
  m.delete_vertex(stray);
  ImcObjectMeta meta;
  meta.kind = ObjectKind::pipes;
  meta.transform = odd_transform();
  meta.pipes = set;
  const std::string bytes = write_imc_ply(m, meta);
  auto r = read_imc_ply(bytes, "pipes.ply");
  REQUIRE_MESSAGE(r.ok(), r.error().message());
  check_same_mesh(r.value().data, m);
  // The expected skeleton: the same pipes, ring ids renumbered as the file's vertices.
  std::vector<std::uint32_t> index(m.vertex_slots());
  std::uint32_t n = 0;
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i)
    if (!m.is_deleted(VertexId(i))) index[i] = n++;
  CHECK(n < m.vertex_slots());  // the deleted cap makes the renumbering matter
  ImcObjectMeta want = meta;
  for (Pipe& p : want.pipes.pipes)
    for (PipeEnd* e : {&p.front, &p.back})
      for (VertexId& v : e->ring) v = VertexId(index[v.idx]);
  CHECK(*r.value().meta == want);
  // Loaded in the file's coordinates, the mesh keeps the file's vertex order, so the
  // ring ids name the same ring vertices in the loaded Mesh (what scene mode relies on).
  ImportOptions keep;
  keep.target_radius = 0.0f;
  auto loaded = build_mesh(r.value().data, "pipes.ply", keep);
  REQUIRE(loaded.ok());
  CHECK(loaded.value().report.merged_vertices == 0);
  CHECK(loaded.value().report.removed_vertices == 0);
  CHECK(loaded.value().report.split_vertices == 0);
  for (const Pipe& p : want.pipes.pipes)
    for (const PipeEnd* e : {&p.front, &p.back})
      for (VertexId v : e->ring)
        CHECK(loaded.value().mesh.position(v) == r.value().data.positions[v.idx]);
}

TEST_CASE("IMC PLY: a plain PLY (ours before, or anyone's) reads with no metadata") {
  auto made = make_primitive(Shape::cube, 0.2f, {0, 0, 0}, {});
  REQUIRE(made.ok());
  const std::string plain = write_ply(mesh_to_data(made.value()));
  REQUIRE(plain.find("comment IMC mesh\n") != std::string::npos);
  auto r = read_imc_ply(plain, "plain.ply");
  REQUIRE(r.ok());
  CHECK_FALSE(r.value().meta.has_value());
  CHECK(r.value().data.positions == mesh_to_data(made.value()).positions);
  auto broken = read_imc_ply("ply\nformat ascii 1.0\nelement vertex 1\nend_header\n", "b.ply");
  REQUIRE_FALSE(broken.ok());  // parse_ply's own errors come through unchanged
  CHECK(broken.error().message() == "b.ply: element vertex has no property 'x'");
}

// A one-triangle IMC file with `comments` (each a full "comment IMC ..." line).
std::string with_comments(const std::string& comments) {
  return "ply\nformat ascii 1.0\n" + comments +
         "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
}
std::string error_of(const std::string& comments) {
  auto r = read_imc_ply(with_comments(comments), "m.ply");
  return r.ok() ? std::string("(no error)") : r.error().message();
}

// Errors found only at the end of the header (a missing or inconsistent line) name the
// end_header line.
TEST_CASE("IMC PLY: a malformed IMC comment refuses the load, naming its line") {
  const std::string ok = "comment IMC object 1\ncomment IMC kind blob\n";
  CHECK(error_of(ok) == "(no error)");
  CHECK(error_of("comment IMC kind blob\n") == "m.ply:3: IMC comment: 'object 1' must come first");
  CHECK(error_of("comment IMC object 2\n") ==
        "m.ply:3: IMC comment: unsupported IMC object version '2' (this reader knows 1)");
  CHECK(error_of("comment IMC object 1\n") == "m.ply:10: IMC comment: no 'kind' line");
  CHECK(error_of(ok + "comment IMC kind blob\n") == "m.ply:5: IMC comment: a second 'kind' line");
  CHECK(error_of("comment IMC object 1\ncomment IMC kind teapot\n") ==
        "m.ply:4: IMC comment: unknown kind 'teapot' (blob, landscape, pipes or imported)");
  CHECK(error_of(ok + "comment IMC position 1 2\n") ==
        "m.ply:5: IMC comment: 'position' expects 3 numbers, got 2");
  CHECK(error_of(ok + "comment IMC position 1 nan 2\n") ==
        "m.ply:5: IMC comment: 'position': 'nan' is not a finite number");
  CHECK(error_of(ok + "comment IMC rotation 1 1 0 0\n") ==
        "m.ply:5: IMC comment: 'rotation' is not a unit quaternion (|q|^2 = 2)");
  CHECK(error_of(ok + "comment IMC scale 0\n") ==
        "m.ply:5: IMC comment: 'scale' must be > 0, got 0");
  CHECK(error_of(ok + "comment IMC colour red\n") == "m.ply:5: IMC comment: unknown key 'colour'");
  CHECK(error_of(ok + "comment IMC pipes 0\n") ==
        "m.ply:12: IMC comment: 'pipes' in an object of kind blob");
  const std::string pipes = "comment IMC object 1\ncomment IMC kind pipes\ncomment IMC pipes 1\n";
  CHECK(error_of(pipes) == "m.ply:12: IMC comment: 'pipes 1' but 0 pipe lines");
  CHECK(error_of(pipes + "comment IMC pipe 0 radius 0.1 sides 6\n") ==
        "m.ply:6: IMC comment: pipe 0: expected 'radius R sides S front_index F colour r g b a "
        "points K'");
  const std::string head =
      pipes + "comment IMC pipe 0 radius 0.1 sides 6 front_index 0 colour 1 0 0 1 points 2\n";
  CHECK(error_of(head) == "m.ply:13: IMC comment: pipe 0 declares 2 points, has 0");
  CHECK(error_of(head + "comment IMC pipe 0 points 0 0\n") ==
        "m.ply:7: IMC comment: pipe 0: 'points' expects x y z triples");
  CHECK(error_of(head + "comment IMC pipe 0 back frame 1 0 0 ring 0 1 3\n") ==
        "m.ply:7: IMC comment: pipe 0: ring vertex '3' is not a vertex index (< 3)");
  CHECK(error_of(head + "comment IMC pipe 1 points 0 0 0\n") ==
        "m.ply:7: IMC comment: pipe 1 before its 'radius' line");
  CHECK(error_of(head + "comment IMC pipe 0 points 0 0 0 1 1 1\n"
                        "comment IMC pipe 0 front frame 1 0 0 ring\n") == "(no error)");
}

// The bundled sample tests/mesh/data/imc_blob.ply is this writer's output, byte for
// byte (IMC_UPDATE_GOLDEN=1 rewrites it); ctest imc_ply_assimp opens it with assimp.
TEST_CASE("IMC PLY: the bundled sample is what the writer writes") {
  TessellationParams coarse;
  coarse.edge_length = 0.5f;
  auto made = make_primitive(Shape::cube, 0.2f, {0, 0, 0}, coarse);
  REQUIRE(made.ok());
  Mesh& m = made.value();
  for (std::uint32_t i = 0; i < m.vertex_slots(); ++i)
    m.set_color(VertexId(i), {0.9f, 0.1f, 0.1f, 1.0f});
  ImcObjectMeta meta;
  meta.kind = ObjectKind::blob;
  meta.transform.position_m = {0.0f, 1.1f, -0.3f};
  const std::string bytes = write_imc_ply(m, meta);
  const std::string path = IMC_SOURCE_DIR "/tests/mesh/data/imc_blob.ply";
  if (std::getenv("IMC_UPDATE_GOLDEN") != nullptr) std::ofstream(path, std::ios::binary) << bytes;
  std::ifstream in(path, std::ios::binary);
  const std::string golden((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(golden == bytes);
}

}  // namespace
}  // namespace imc::mesh
