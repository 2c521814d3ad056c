// Load what was saved, as it was (issue 14 item 3): every object kind saved by the save
// tool comes back through a load tool with its modeller, transform, exact positions and
// colours, and for pipes its editable skeleton; saving it again gives the same bytes.
// Files from elsewhere load as new objects; a broken file is a message and nothing else.
#include <doctest/doctest.h>

#include <string>

#include "master/master_core.h"
#include "mesh/import.h"
#include "mesh/ply_meta.h"
#include "mesh/validate.h"
#include "tests/master/input_script.h"

namespace imc::master {
namespace {

using namespace protocol;

MasterOptions as_saved(bool scene_mode = true) {
  MasterOptions o;
  o.scene_mode = scene_mode;
  o.load_as_saved = true;
  return o;
}

// The save tool's file for the active object.
SavedMesh save(MasterCore& m, const std::string& name = "saved.ply") {
  (void)m.use_tool(room::ToolId::save);
  auto requests = m.take_save_requests();
  REQUIRE(requests.size() == 1);
  const std::string& b = requests[0].ply_bytes;
  return SavedMesh{name, MeshFormat::ply, Bytes(b.begin(), b.end())};
}

std::vector<Command> load(MasterCore& m, SavedMesh file) {
  m.set_recent_saves({std::move(file)});
  return m.use_tool(room::ToolId::load_0);
}

void move_active(MasterCore& m, const Transform& t) {
  auto c = m.submit(ObjectCommand{
      .op = ObjectOp::grab, .object_id = m.scene().objects().active_id, .transform = t});
  REQUIRE_MESSAGE(c.ok(), c.error().message());
}

const Transform kPlace{{0.4f, 0.9f, -0.6f}, {0.8660254f, 0.0f, 0.5f, 0.0f}, 1.5f};

void draw_stroke(MasterCore& m) {
  testing::InputScript s({0.0, 1.5, 0.7}, {0.0, 1.3, 0.3});
  s.hold(0.1).trigger(true).move({0.3, 1.3, -0.2}, 0.6).trigger(false).hold(0.1);
  for (const InputFrame& f : s.frames()) (void)m.on_input(f);
}

template <class C>
int count(const std::vector<Command>& cs) {
  int n = 0;
  for (const Command& c : cs) n += std::holds_alternative<C>(c) ? 1 : 0;
  return n;
}

TEST_CASE("load as saved: a landscape comes back with its materials, place and +y drag") {
  MasterCore m(as_saved());
  (void)m.start();
  move_active(m, kPlace);
  const mesh::MeshData before = mesh::mesh_to_data(m.scene().mesh());
  const SavedMesh file = save(m);
  (void)m.use_tool(room::ToolId::blob_sphere);  // another object is active now
  const std::uint32_t next = m.scene().objects().next_id;
  const auto sent = load(m, file);
  REQUIRE(count<LoadMesh>(sent) == 1);
  CHECK(m.scene().objects().active_id == next);  // a new object
  CHECK(m.scene().objects().active_transform == kPlace);
  CHECK(m.scene().creation().kind == ModellerKind::landscape);
  CHECK(m.scene().creation().mesh_format == MeshFormat::ply_object);
  CHECK(m.scene().state().drag.constrained);
  const mesh::MeshData after = mesh::mesh_to_data(m.scene().mesh());
  CHECK(after.positions == before.positions);
  CHECK(after.colors == before.colors);  // the four material weights, bit for bit
  CHECK(after.triangles == before.triangles);
  CHECK(save(m).bytes == file.bytes);  // the round trip is exact
  CHECK(m.scene().hash() == m.scene().full_hash());
}

TEST_CASE("load as saved: a blob keeps its coordinates and colours; undo and redo are exact") {
  MasterCore m(as_saved());
  (void)m.start();
  (void)m.use_tool(room::ToolId::blob_cube);
  auto paint = m.submit(SetColor{.color = {0.9f, 0.1f, 0.2f, 1.0f}});
  REQUIRE(paint.ok());
  move_active(m, kPlace);
  const mesh::MeshData before = mesh::mesh_to_data(m.scene().mesh());
  const SavedMesh file = save(m);
  const std::size_t objects = m.scene().objects().parked.size();
  (void)load(m, file);
  CHECK(m.scene().creation().kind == ModellerKind::blob);
  CHECK(m.scene().creation().shape == BlobShape::none);  // a blob, saved again as a blob
  CHECK(m.scene().objects().parked.size() == objects + 1);
  CHECK(m.scene().objects().active_transform == kPlace);
  CHECK(mesh::mesh_to_data(m.scene().mesh()).positions == before.positions);
  CHECK(mesh::mesh_to_data(m.scene().mesh()).colors == before.colors);
  const SavedMesh again = save(m);
  CHECK(again.bytes == file.bytes);
  auto reread = mesh::read_imc_ply(
      std::string_view(reinterpret_cast<const char*>(again.bytes.data()), again.bytes.size()),
      "again.ply");
  REQUIRE(reread.ok());
  CHECK(reread->meta->kind == mesh::ObjectKind::blob);
  // The new object and its load are one edit.
  const std::uint64_t loaded = m.scene().hash();
  const std::size_t loaded_bytes = m.scene().to_bytes().size();
  REQUIRE(m.use_tool(room::ToolId::undo).size() > 0);
  CHECK(m.scene().objects().parked.size() == objects);
  REQUIRE(m.use_tool(room::ToolId::redo).size() > 0);
  CHECK(m.scene().objects().parked.size() == objects + 1);
  CHECK(mesh::mesh_to_data(m.scene().mesh()).positions == before.positions);
  CHECK(m.scene().objects().active_transform == kPlace);
  CHECK(loaded_bytes > 0);
  (void)loaded;
}

TEST_CASE("load as saved: pipes come back as editable pipes") {
  MasterCore m(as_saved());
  (void)m.start();
  (void)m.use_tool(room::ToolId::pipes);
  draw_stroke(m);
  const mesh::PipeSet drawn = m.scene().state().pipes.set;
  REQUIRE(drawn.pipes.size() == 1);
  const SavedMesh file = save(m);
  (void)m.use_tool(room::ToolId::landscape);
  (void)load(m, file);
  REQUIRE(m.scene().creation().kind == ModellerKind::pipes);
  const mesh::PipeSet& got = m.scene().state().pipes.set;
  REQUIRE(got.pipes.size() == 1);
  CHECK(got.pipes[0].centreline == drawn.pipes[0].centreline);
  CHECK(got.pipes[0].radius_m == drawn.pipes[0].radius_m);
  CHECK(got.pipes[0].sides == drawn.pipes[0].sides);
  CHECK(got.pipes[0].color == drawn.pipes[0].color);
  CHECK(got.pipes[0].back.frame_x == drawn.pipes[0].back.frame_x);
  for (mesh::VertexId v : got.pipes[0].back.ring) CHECK(m.scene().mesh().is_live(v));
  CHECK(save(m).bytes == file.bytes);
  // Editable: a stroke that starts at its back end extends the loaded pipe.
  const std::size_t points = got.pipes[0].centreline.size();
  testing::InputScript s({0.0, 1.5, 0.7}, {0.3, 1.3, -0.2});
  s.hold(0.1).trigger(true).move({0.5, 1.4, -0.5}, 0.4).trigger(false).hold(0.1);
  for (const InputFrame& f : s.frames()) (void)m.on_input(f);
  REQUIRE(m.scene().state().pipes.set.pipes.size() == 1);
  CHECK(m.scene().state().pipes.set.pipes[0].centreline.size() > points);
  CHECK(mesh::validate(m.scene().mesh()).ok());
}

TEST_CASE("load as saved: a one-object session puts the file's transform into the positions") {
  MasterCore source(as_saved());
  (void)source.start();
  (void)source.use_tool(room::ToolId::blob_cube);
  move_active(source, kPlace);
  const SavedMesh file = save(source);
  const mesh::MeshData object = mesh::mesh_to_data(source.scene().mesh());

  MasterCore m(as_saved(false));
  (void)m.start();
  (void)load(m, file);
  CHECK(m.scene().creation().mesh_format == MeshFormat::ply_room);
  CHECK(m.scene().objects().is_default());
  const mesh::MeshData room = mesh::mesh_to_data(m.scene().mesh());
  REQUIRE(room.positions.size() == object.positions.size());
  // p_room = position + rotation * (scale * p): a half turn about y by 60 degrees here.
  const glm::vec3 p = object.positions[0];
  const double c = 0.5, s = 0.8660254037844386;  // cos, sin of 60 degrees
  const glm::dvec3 want(0.4 + 1.5 * (c * p.x + s * p.z), 0.9 + 1.5 * p.y,
                        -0.6 + 1.5 * (-s * p.x + c * p.z));
  CHECK(room.positions[0].x == doctest::Approx(want.x).epsilon(1e-5));
  CHECK(room.positions[0].y == doctest::Approx(want.y).epsilon(1e-5));
  CHECK(room.positions[0].z == doctest::Approx(want.z).epsilon(1e-5));
}

TEST_CASE("load as saved: files from elsewhere load as new blobs, with their colours") {
  MasterCore m(as_saved());
  (void)m.start();
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 255 0 0\n1 0 0 255 0 0\n0 1 0 0 0 255\n0 0 1 0 0 255\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::uint32_t next = m.scene().objects().next_id;
  (void)load(m, SavedMesh{"scan.ply", MeshFormat::ply, Bytes(ply.begin(), ply.end())});
  CHECK(m.scene().objects().active_id == next);
  CHECK(m.scene().creation().shape == BlobShape::imported);
  CHECK(m.scene().creation().mesh_format == MeshFormat::ply);
  CHECK(m.scene().mesh().face_count() == 4);
  CHECK(mesh::mesh_to_data(m.scene().mesh()).colors.front() == glm::vec4(1, 0, 0, 1));
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  (void)load(m, SavedMesh{"box.obj", MeshFormat::obj, Bytes(obj.begin(), obj.end())});
  CHECK(m.scene().creation().mesh_format == MeshFormat::obj);
  CHECK(m.scene().mesh().face_count() == 12);  // six quads, two triangles each
}

TEST_CASE("load as saved: a broken file is a message on the info screen and changes nothing else") {
  MasterCore m(as_saved());
  (void)m.start();
  (void)m.use_tool(room::ToolId::blob_cube);
  const std::uint32_t active = m.scene().objects().active_id;
  const std::uint32_t next = m.scene().objects().next_id;
  const std::uint32_t faces = m.scene().mesh().face_count();
  const std::string bad =
      "ply\nformat ascii 1.0\ncomment IMC mesh\ncomment IMC object 1\ncomment IMC kind teapot\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const auto sent = load(m, SavedMesh{"bad.ply", MeshFormat::ply, Bytes(bad.begin(), bad.end())});
  REQUIRE(sent.size() == 1);
  REQUIRE(std::holds_alternative<InfoMessage>(sent[0]));
  CHECK(std::get<InfoMessage>(sent[0]).text ==
        "Cannot load bad.ply:5: IMC comment: unknown kind 'teapot' (blob, landscape, pipes or "
        "imported)");
  CHECK(m.scene().state().info.text == std::get<InfoMessage>(sent[0]).text);
  CHECK(m.scene().objects().active_id == active);
  CHECK(m.scene().objects().next_id == next);
  CHECK(m.scene().mesh().face_count() == faces);
  const std::string truncated = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n";
  const auto cut =
      load(m, SavedMesh{"cut.ply", MeshFormat::ply, Bytes(truncated.begin(), truncated.end())});
  REQUIRE(cut.size() == 1);
  CHECK(std::get<InfoMessage>(cut[0]).text.rfind("Cannot load cut.ply", 0) == 0);
  CHECK(m.scene().objects().next_id == next);
}

TEST_CASE("load as saved is off for older captures: a load is a blob of the standard size") {
  MasterOptions old;
  old.scene_mode = true;
  MasterCore source(as_saved());
  (void)source.start();
  const SavedMesh land = save(source);
  MasterCore m(old);
  (void)m.start();
  (void)m.use_tool(room::ToolId::blob_cube);
  (void)load(m, land);
  CHECK(m.scene().creation().kind == ModellerKind::blob);
  CHECK(m.scene().creation().shape == BlobShape::imported);
  CHECK(m.scene().creation().mesh_format == MeshFormat::ply);
}

TEST_CASE("save at reduced quality: a simplified copy of the active object, colours kept") {
  MasterOptions o = as_saved();
  o.gallery_after_write = true;
  MasterCore m(o);
  (void)m.start();
  (void)m.use_tool(room::ToolId::blob_sphere);
  (void)m.take_save_requests();
  const std::uint64_t hash = m.scene().hash();
  const std::uint32_t faces = m.scene().mesh().face_count();
  REQUIRE(m.save_reduced(0.25f).ok());
  CHECK(m.scene().hash() == hash);  // the program reports the write, as for the save tool
  auto requests = m.take_save_requests();
  REQUIRE(requests.size() == 1);
  CHECK(requests[0].tool == "blob-25pct");
  auto file = mesh::read_imc_ply(requests[0].ply_bytes, "reduced.ply");
  REQUIRE_MESSAGE(file.ok(), file.error().message());
  CHECK(file->meta->kind == mesh::ObjectKind::blob);
  const std::size_t kept = file->data.triangle_count();
  CHECK(kept <= faces / 4);
  CHECK(kept + 2 >= faces / 4);
  CHECK(file->data.colors.size() == file->data.positions.size());
  // It loads as it was saved, like any save.
  (void)load(m, SavedMesh{"reduced.ply", MeshFormat::ply,
                          Bytes(requests[0].ply_bytes.begin(), requests[0].ply_bytes.end())});
  CHECK(m.scene().mesh().face_count() == kept);
  CHECK(mesh::validate(m.scene().mesh()).ok());

  CHECK(m.save_reduced(1.0f).error().message() ==
        "save at reduced quality: keep between 0 and 100 % of the faces, got 100 %");
  (void)m.use_tool(room::ToolId::pipes);
  CHECK(m.save_reduced(0.5f).error().message() == "save at reduced quality: pipes are saved whole");
  MasterCore plain(as_saved());
  (void)plain.start();
  CHECK(plain.save_reduced(0.5f).error().message() ==
        "save at reduced quality: needs the mesh library (the program reports the write)");
  CHECK(m.take_save_requests().empty());
}

}  // namespace
}  // namespace imc::master
