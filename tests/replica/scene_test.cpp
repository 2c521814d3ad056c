// Scene: canonical bytes, hash (incremental == full == from bytes), apply of every
// replicated command, validation reports, and from_bytes on corrupt input.
#include "replica/scene.h"

#include <doctest/doctest.h>

#include <random>

#include "mesh/serialize.h"
#include "mesh/state_hash.h"
#include "mesh/validate.h"
#include "protocol/bytes.h"
#include "protocol/snapshot_blob.h"
#include "tests/replica/scene_fixture.h"

namespace imc::replica {
namespace {

using namespace protocol;
using testing::make_create;
using testing::stamp;

void check_hashes(const Scene& s) {
  const auto bytes = s.to_bytes();
  const auto from_bytes = Scene::hash_of_bytes(bytes);
  REQUIRE(from_bytes.ok());
  CHECK(s.hash() == s.full_hash());
  CHECK(s.hash() == from_bytes.value());
  auto back = Scene::from_bytes(bytes);
  REQUIRE_MESSAGE(back.ok(), (back.ok() ? std::string() : back.error().message()));
  CHECK(back.value().hash() == s.hash());
  CHECK(back.value().to_bytes() == bytes);
}

TEST_CASE("scene: the empty scene round-trips and its three hashes agree") {
  Scene s;
  check_hashes(s);
  const auto bytes = s.to_bytes();
  CHECK(bytes.size() > kSceneHeaderBytes);
  CHECK(std::equal(kSceneMagic, kSceneMagic + 4, bytes.begin()));
}

TEST_CASE("scene: every non-mesh command changes the state it names, and the hash") {
  Scene master;
  std::uint64_t previous = master.hash();
  auto apply = [&](Command c) {
    stamp(master, std::move(c));
    check_hashes(master);
    CHECK(master.hash() != previous);
    previous = master.hash();
  };
  apply(SetQuality{.edge_length_m = 0.05f});
  CHECK(master.state().quality_edge_length_m == 0.05f);
  CHECK(master.mesh().params().edge_length == 0.05f);
  apply(SetQuality{.edge_length_m = 1e-9f});
  CHECK(master.state().quality_edge_length_m == 0.002f);  // clamped: no runaway tessellation
  apply(SetQuality{.edge_length_m = 0.05f});
  apply(SetCursorRadius{.radius_m = 0.2f});
  CHECK(master.state().cursor_radius_m == 0.2f);
  apply(SetColor{.color = {0.1f, 0.2f, 0.3f, 1}});
  CHECK(master.state().color == Rgba{0.1f, 0.2f, 0.3f, 1});
  apply(SetEditMode{.mode = EditMode::paint});
  CHECK(master.state().edit_mode == EditMode::paint);
  apply(SetSelectedPiece{.piece_id = 3});
  CHECK(master.state().selected_piece == 3);
  apply(SetInUse{.in_use = true});
  CHECK(master.state().in_use);
  apply(SetDraggingParams{.direction = {1, 0, 0}, .constrained = true, .falloff_m = 0.3f});
  CHECK(master.state().drag.constrained);
  CHECK(master.state().drag.falloff_m == 0.3f);
  apply(SetDragging{.dragging = true});
  CHECK(master.state().drag.dragging);
  apply(ToolMode{.tool_set = 2});
  apply(ToolSelect{.tool_id = 7});
  apply(ToolHighlight{.tool_id = 9, .highlighted = true, .color = {1, 0, 0, 1}});
  CHECK(master.state().tools.highlighted == 9);
  apply(ToolHighlight{.tool_id = 9, .highlighted = false});
  CHECK(master.state().tools.highlighted == kNoTool);
  apply(InfoMessage{.text = "hello", .duration_ms = 1500});
  CHECK(master.state().info.text == "hello");
  CHECK(master.state().info.duration_ms == 1500);
  CHECK(master.state().info.message_seq == master.last_seq());
  apply(InfoFixed{.fixed = true});
  apply(InfoMessage{.text = "ignored while fixed"});  // only the seq changes
  CHECK(master.state().info.text == "hello");
  apply(InfoTexture{.image_id = 4, .image_bytes = {1, 2, 3}});
  CHECK(master.state().info.texture_id == 0);
  apply(InfoFixed{.fixed = false});
  apply(InfoTexture{.image_id = 4, .image_bytes = {1, 2, 3}});
  CHECK(master.state().info.texture_bytes == Bytes{1, 2, 3});
  apply(ToggleDebugMesh{});
  CHECK(master.state().debug_mesh);
  apply(ServerShutdown{});
  CHECK(master.is_shut_down());
  CHECK(master.last_seq() == 22);
}

TEST_CASE("scene: validation names the seq, the command and each differing field") {
  Scene master, replica;
  Command c = stamp(master, SetColor{.color = {1, 0, 0, 1}});
  // Wrong seq and wrong hash at once.
  Command late = c;
  set_check_data(late, 5, 0x1234);
  const ApplyResult r = replica.apply(late);
  REQUIRE_FALSE(r.ok());
  CHECK(r.rejection().message() ==
        "seq 5 SET_COLOR rejected: seq expected 1 found 5; pre_state_hash expected "
        "0x0000000000001234 found " +
            hex64(replica.hash()));
  CHECK(replica.last_seq() == 0);
  CHECK(replica.apply(c).ok());
  CHECK(replica.hash() == master.hash());
  // A session command is never applied.
  const ApplyResult s = replica.apply(Hello{});
  REQUIRE_FALSE(s.ok());
  CHECK(s.rejection().message() ==
        "seq 0 HELLO rejected: command expected a replicated command found HELLO");
}

TEST_CASE("scene: ACTION checks the vertex id, position bits and degree") {
  Scene master;
  stamp(master, SetQuality{.edge_length_m = 0.08f});
  stamp(master, make_create(ModellerKind::blob, BlobShape::sphere, {0, 1, 0}, 0.3f));
  Scene replica = Scene::from_bytes(master.to_bytes()).value();
  Action a{.button = 2,
           .radius = 0.1f,
           .vertex_id = 3,
           .sculpt = SculptDirection::outward,
           .strength = 0.01f};
  a.seq = master.last_seq() + 1;
  a.pre_state_hash = master.hash();
  testing::fill_vertex(master, a);
  const std::uint32_t degree = master.mesh().degree(mesh::VertexId(3));
  Action bad = a;
  bad.vertex_degree = degree + 1;
  bad.vertex_position[1] =
      std::bit_cast<float>(std::bit_cast<std::uint32_t>(a.vertex_position[1]) ^ 1u);
  const ApplyResult r = replica.apply(bad);
  REQUIRE_FALSE(r.ok());
  const std::string msg = r.rejection().message();
  CHECK(msg.find("seq 3 ACTION rejected: vertex_position expected (") == 0);
  CHECK(msg.find("; vertex_degree expected " + std::to_string(degree + 1) + " found " +
                 std::to_string(degree)) != std::string::npos);
  REQUIRE(r.rejection().differences.size() == 2);
  CHECK(r.rejection().differences[0].field == "vertex_position");
  Action missing = a;
  missing.vertex_id = 1u << 30;
  const ApplyResult m = replica.apply(missing);
  REQUIRE_FALSE(m.ok());
  CHECK(m.rejection().message() ==
        "seq 3 ACTION rejected: vertex_id expected 1073741824 live found absent (" +
            std::to_string(replica.mesh().vertex_slots()) + " slots)");
  CHECK(replica.apply(a).ok());
  CHECK(master.apply(a).ok());
  CHECK(replica.hash() == master.hash());
}

TEST_CASE(
    "scene: a modelling session keeps the mesh valid and every hash equal to the recomputation") {
  Scene master;
  const auto commands = testing::scripted_session(master);
  Scene replica;
  for (const Command& c : commands) {
    const ApplyResult r = replica.apply(c);
    REQUIRE_MESSAGE(r.ok(), (r.ok() ? std::string() : r.rejection().message()));
    check_hashes(replica);  // a snapshot at any point (mid-drag included) restores
  }
  CHECK(replica.hash() == master.hash());
  CHECK(replica.to_bytes() == master.to_bytes());
  CHECK(mesh::validate(replica.mesh()).ok());
  check_hashes(replica);
  CHECK(replica.creation().kind == ModellerKind::landscape);
}

TEST_CASE("scene: RESET rebuilds the current modeller, CREATE of pipes empties the mesh") {
  Scene master;
  stamp(master, SetQuality{.edge_length_m = 0.08f});
  stamp(master, make_create(ModellerKind::blob, BlobShape::cube, {0, 1, 0}, 0.25f));
  const auto fresh = mesh::serialize(master.mesh());
  stamp(master, Action{.button = 2,
                       .radius = 0.2f,
                       .vertex_id = 5,
                       .sculpt = SculptDirection::outward,
                       .strength = 0.05f});
  CHECK(mesh::serialize(master.mesh()) != fresh);
  stamp(master, Reset{});
  CHECK(mesh::serialize(master.mesh()) == fresh);
  stamp(master, make_create(ModellerKind::pipes, BlobShape::none, {}, 0));
  CHECK(master.mesh().vertex_count() == 0);
  check_hashes(master);
}

TEST_CASE("scene: from_bytes names what is wrong and where") {
  Scene master;
  testing::scripted_session(master);
  const auto good = master.to_bytes();
  auto error_of = [](std::vector<std::uint8_t> b) {
    auto r = Scene::from_bytes(b);
    REQUIRE_FALSE(r.ok());
    return r.error().message();
  };
  CHECK(error_of({1, 2, 3}) ==
        "scene at offset 0: truncated header: need 28 bytes for scene header, 3 left");
  auto b = good;
  b[0] = 'X';
  CHECK(error_of(b).find("scene at offset 0: magic: expected IMSC, got ") == 0);
  b = good;
  b[4] = 9;
  CHECK(error_of(b) == "scene at offset 4: unsupported scene format version: expected 1..3, got 9");
  b = good;
  b[16] = 2;
  CHECK(error_of(b) == "scene at offset 16: flags: expected 0 or 1, got 2");
  b = good;
  b[20] = 0xFF;
  b[21] = 0xFF;
  b[22] = 0xFF;
  CHECK(error_of(b).find("scene at offset 20: section sizes mismatch") == 0);
  // Creation section: kind is its first byte (after version 2's 36-byte header: the
  // session has an undo history).
  REQUIRE(protocol::load_u32(good.data() + 4) == 2);
  b = good;
  b[kSceneHeaderBytesV2] = 7;
  CHECK(error_of(b) == "scene at offset 36: kind: expected 0..2, got 7");
  // The mesh's own checks are reported as the mesh decoder words them, at their offset
  // in the scene bytes: the mesh's last byte cut (before the history section).
  b = good;
  const std::uint64_t history_len = protocol::load_u64(b.data() + kSceneHeaderBytes);
  b.erase(b.end() - static_cast<std::ptrdiff_t>(history_len) - 1);
  b[kSceneHeaderBytes] = static_cast<std::uint8_t>(history_len);  // the history unchanged
  const std::size_t mesh_at = Scene::section_offsets(good).front();
  const auto inner = mesh::deserialize(
      std::span(b).subspan(mesh_at, b.size() - mesh_at - static_cast<std::size_t>(history_len)));
  REQUIRE_FALSE(inner.ok());
  const std::string inner_text = inner.error().message();  // "mesh bytes at offset N: ..."
  const std::size_t colon = inner_text.find(": ");
  CHECK(error_of(b) == "scene mesh at offset " +
                           std::to_string(mesh_at + inner.error().where().offset().value()) +
                           inner_text.substr(colon));
  // The history's: an entry longer than the bytes left.
  b = good;
  b.resize(b.size() - 1);
  b[kSceneHeaderBytes] = static_cast<std::uint8_t>(history_len - 1);
  b[kSceneHeaderBytes + 1] = static_cast<std::uint8_t>((history_len - 1) >> 8);
  b[kSceneHeaderBytes + 2] = static_cast<std::uint8_t>((history_len - 1) >> 16);
  CHECK(error_of(b).find(": truncated body: need ") != std::string::npos);
}

TEST_CASE("scene: from_bytes never crashes on truncations and bit flips") {
  Scene master;
  testing::scripted_session(master);
  const auto good = master.to_bytes();
  for (std::size_t n = 0; n < good.size(); n += 1 + n / 64) {
    CHECK_FALSE(Scene::from_bytes(std::span(good).first(n)).ok());
  }
  std::mt19937_64 rng(42);
  int accepted = 0;
  for (int i = 0; i < 300; ++i) {
    auto b = good;
    const std::size_t at = rng() % b.size();
    b[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    auto r = Scene::from_bytes(b);
    if (r.ok()) {
      ++accepted;
      // A flip that decodes is a different state: the hash sees it.
      CHECK(r.value().hash() != master.hash());
      CHECK(r.value().hash() == Scene::hash_of_bytes(b).value());
    }
  }
  CHECK(accepted > 0);  // most flips land in float payloads, which stay decodable
}

TEST_CASE("scene: MESH_SAVED keeps the last five saves, newest first, in the bytes and the hash") {
  Scene master;
  testing::scripted_session(master);
  const auto before = master.to_bytes();
  const std::uint64_t mesh_hash = mesh::full_state_hash(master.mesh());
  std::vector<std::uint64_t> hashes{master.hash()};
  for (int i = 1; i <= 7; ++i) {
    stamp(master, MeshSaved{.name = "blob " + std::to_string(i)});
    check_hashes(master);
    hashes.push_back(master.hash());
  }
  CHECK(mesh::full_state_hash(master.mesh()) == mesh_hash);  // saving leaves the mesh alone
  const auto& g = master.state().gallery;
  REQUIRE(g.size() == kGallerySaves);
  for (std::size_t i = 0; i < g.size(); ++i) {
    CHECK(g[i].name == "blob " + std::to_string(7 - i));
    CHECK(g[i].seq == master.last_seq() - i);
  }
  for (std::size_t i = 1; i < hashes.size(); ++i) CHECK(hashes[i] != hashes[i - 1]);
  // The gallery is written only once there is one (a session without saves keeps its bytes).
  CHECK(master.to_bytes().size() == before.size() + 4 + 5 * (4 + 6 + 8));

  // Two Scenes that differ only in a gallery name differ in hash; a restore keeps it.
  Scene other = master;
  CHECK(other.hash() == master.hash());
  other.mutable_state_for_corruption().gallery[4].name = "blob x";
  CHECK(other.hash() != master.hash());
  CHECK(other.hash() == other.full_hash());
  auto restored = Scene::from_bytes(master.to_bytes());
  REQUIRE(restored.ok());
  CHECK(restored.value().state().gallery == g);
  CHECK(restored.value().hash() == master.hash());
  // A later command still applies to the restored Scene (same check data).
  Scene r = std::move(restored.value());
  const Command next = stamp(master, SetCursorRadius{.radius_m = 0.25f});
  CHECK(r.apply(next).ok());
  CHECK(r.hash() == master.hash());
}

TEST_CASE("scene: a gallery list that is empty or too long is refused by from_bytes") {
  Scene master;
  stamp(master, SetQuality{.edge_length_m = 0.06f});
  stamp(master, MeshSaved{.name = "ab"});
  auto bytes = master.to_bytes();
  const std::uint32_t creation_len = protocol::load_u32(bytes.data() + 20);
  const std::uint32_t modeller_len = protocol::load_u32(bytes.data() + 24);
  // The gallery is the last part of the modeller section: count, "ab" (4 + 2), seq
  // (after version 2's header: SET_QUALITY is an edit in the undo history).
  const std::size_t at = kSceneHeaderBytesV2 + creation_len + modeller_len - (4 + 4 + 2 + 8);
  REQUIRE(protocol::load_u32(bytes.data() + at) == 1);
  auto with_count = [&](std::uint8_t n) {
    auto b = bytes;
    b[at] = n;
    auto r = Scene::from_bytes(b);
    REQUIRE_FALSE(r.ok());
    return r.error().message();
  };
  CHECK(with_count(0) ==
        "scene at offset " + std::to_string(at) + ": gallery: expected 1..5 entries, got 0");
  // Six entries cannot fit the bytes left: refused before allocating.
  CHECK(with_count(6) == "scene at offset " + std::to_string(at + 4) +
                             ": truncated header: need 72 bytes for gallery, 14 left");
}

}  // namespace
}  // namespace imc::replica

namespace imc::replica {
namespace {

TEST_CASE("scene: a landscape drag moves vertices along +y only (constrained by CREATE)") {
  Scene master;
  stamp(master, SetQuality{.edge_length_m = 0.08f});
  stamp(master, make_create(ModellerKind::landscape, BlobShape::none, {0, 0.8f, 0}, 0.5f));
  CHECK(master.state().drag.constrained);
  const std::uint32_t v = testing::live_vertex(master, master.mesh().vertex_slots() / 2);
  const glm::vec3 before = master.mesh().position(mesh::VertexId(v));
  stamp(master, Action{.button = 1, .radius = 0.25f, .vertex_id = v, .phase = DragPhase::begin});
  CHECK(master.state().drag.has_selection);
  CHECK(master.state().drag.selection.metric == mesh::DistanceMetric::horizontal);
  stamp(master, Action{.button = 1,
                       .radius = 0.25f,
                       .vertex_id = v,
                       .phase = DragPhase::move,
                       .drag_displacement = {0.3f, 0.1f, -0.2f}});
  const glm::vec3 after = master.mesh().position(mesh::VertexId(v));
  CHECK(after.x == before.x);
  CHECK(after.z == before.z);
  CHECK(after.y == doctest::Approx(before.y + 0.1f).epsilon(1e-5));
  stamp(master, Action{.button = 1,
                       .radius = 0.25f,
                       .vertex_id = v,
                       .phase = DragPhase::end,
                       .drag_displacement = {0.3f, 0.1f, -0.2f}});
  CHECK_FALSE(master.state().drag.has_selection);
  CHECK_FALSE(master.state().drag.dragging);
  CHECK(mesh::validate(master.mesh()).ok());
}

TEST_CASE("scene: pipe strokes start new pipes or extend the nearest end") {
  Scene master;
  stamp(master, SetQuality{.edge_length_m = 0.05f});
  stamp(master, make_create(ModellerKind::pipes, BlobShape::none, {}, 0));
  auto stroke = [&](protocol::Vec3 from, protocol::Vec3 to) {
    stamp(master, Action{.button = 1,
                         .position = from,
                         .radius = 0.03f,
                         .vertex_id = protocol::kNoVertex,
                         .phase = DragPhase::begin});
    for (int i = 1; i <= 4; ++i) {
      const float t = static_cast<float>(i) / 4;
      const protocol::Vec3 p{from[0] + (to[0] - from[0]) * t, from[1] + (to[1] - from[1]) * t,
                             from[2] + (to[2] - from[2]) * t};
      stamp(master, Action{.button = 1,
                           .position = p,
                           .radius = 0.03f,
                           .vertex_id = protocol::kNoVertex,
                           .phase = i == 4 ? DragPhase::end : DragPhase::move});
    }
  };
  stroke({0, 1, 0}, {0.4f, 1, 0});
  REQUIRE(master.state().pipes.set.pipes.size() == 1);
  const std::size_t points = master.state().pipes.set.pipes[0].centreline.size();
  CHECK(points > 4);
  stroke({0.41f, 1, 0}, {0.8f, 1.1f, 0});  // starts at the back end: extends pipe 0
  REQUIRE(master.state().pipes.set.pipes.size() == 1);
  CHECK(master.state().pipes.set.pipes[0].centreline.size() > points);
  stroke({0, 1.5f, 0}, {0, 1.5f, 0.4f});  // far from every end: a new pipe
  CHECK(master.state().pipes.set.pipes.size() == 2);
  CHECK(master.mesh().face_count() > 0);
  CHECK(mesh::validate(master.mesh()).ok());
  check_hashes(master);
}

TEST_CASE(
    "scene: LOAD_MESH with bytes that do not parse leaves an empty mesh and says why, identically "
    "everywhere") {
  Scene master, replica;
  LoadMesh bad;
  bad.format = MeshFormat::ply;
  bad.name = "broken.ply";
  bad.bytes = {'p', 'l', 'y', '\n', 'x'};
  const Command c = stamp(master, bad);
  REQUIRE(replica.apply(c).ok());
  CHECK(replica.hash() == master.hash());
  CHECK(replica.mesh().vertex_count() == 0);
  CHECK(replica.state().info.text.rfind("broken.ply", 0) == 0);
  CHECK(replica.creation().shape == BlobShape::imported);
}

TEST_CASE("scene: LOAD_MESH as saved (ply_object) with a broken file or pipes it cannot keep") {
  // A file that does not parse: an empty mesh and the reason, as for a plain load.
  Scene master, replica;
  LoadMesh bad{.format = MeshFormat::ply_object, .name = "broken.ply", .bytes = {'p', 'l', 'y'}};
  const Command c = stamp(master, bad);
  REQUIRE(replica.apply(c).ok());
  CHECK(replica.hash() == master.hash());
  CHECK(replica.mesh().vertex_count() == 0);
  CHECK(replica.state().info.text.rfind("broken.ply", 0) == 0);
  // A pipe skeleton over two coinciding vertices, which the load would merge.
  const std::string pipes =
      "ply\nformat ascii 1.0\ncomment IMC mesh\ncomment IMC object 1\ncomment IMC kind pipes\n"
      "comment IMC position 0 0 0\ncomment IMC rotation 1 0 0 0\ncomment IMC scale 1\n"
      "comment IMC colours rgba\ncomment IMC pipes 0\n"
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 1 0\n3 0 1 2\n";
  const Command p = stamp(master, LoadMesh{.format = MeshFormat::ply_object,
                                           .name = "pipes.ply",
                                           .bytes = Bytes(pipes.begin(), pipes.end())});
  REQUIRE(replica.apply(p).ok());
  CHECK(replica.hash() == master.hash());
  CHECK(replica.mesh().vertex_count() == 0);
  CHECK(
      replica.state().info.text ==
      "pipes.ply: pipe skeleton: expected the file's vertices as they are, got 1 merged, 0 unused");
}

}  // namespace
}  // namespace imc::replica

namespace imc::replica {
namespace {

using namespace protocol;

std::size_t column_segments(const Bytes& blob) {
  const std::uint32_t n = load_u32(blob.data() + 40);
  std::size_t k = 0;
  for (std::uint32_t i = 0; i < n; ++i) k += blob[44 + 9 * i + 8] == kSegmentColumns;
  return k;
}

}  // namespace

TEST_CASE("scene: snapshots split the mesh records into columns and restore bit-exact") {
  Scene master;
  const std::vector<Command> commands = testing::scripted_session(master);
  const auto final_bytes = master.to_bytes();
  const std::vector<SnapshotSection> sections = Scene::snapshot_sections(final_bytes);
  const std::vector<std::size_t> cuts = Scene::section_offsets(final_bytes);
  REQUIRE(sections.size() == cuts.size());
  for (std::size_t i = 0; i < cuts.size(); ++i) CHECK(sections[i].begin == cuts[i]);
  CHECK(record_bytes(sections[1].columns) == mesh::kVertexBytes);
  CHECK(record_bytes(sections[2].columns) == mesh::kHalfEdgeBytes);
  CHECK(record_bytes(sections[3].columns) == mesh::kFaceBytes);
  CHECK(sections[0].columns.empty());
  CHECK(sections.back().columns.empty());  // the last edit of the history

  // Every state of the session (a sphere, drags, sculpting with its clean-up's free
  // lists, the undo history growing): the restored bytes and hash are the master's.
  const SnapshotHasher hasher = [](std::span<const std::uint8_t> raw) {
    return Scene::hash_of_bytes(raw).value();
  };
  Scene replica;
  SnapshotEncoder encoder;  // reuses the segments that did not change, bit-identically
  std::size_t with_columns = 0;
  for (const Command& c : commands) {
    REQUIRE(replica.apply(c).ok());
    const SnapshotContents contents{replica.last_seq(), replica.hash(), replica.to_bytes()};
    const auto secs = Scene::snapshot_sections(contents.raw);
    const Bytes blob = encode_snapshot(contents, 1, secs);
    CHECK(encoder.encode(contents, secs) == blob);
    with_columns += column_segments(blob) > 0;
    const base::Result<SnapshotContents> back = decode_snapshot(blob, Limits{}, hasher);
    REQUIRE(back.ok());
    CHECK(back.value().raw == contents.raw);
    const base::Result<Scene> restored = Scene::from_bytes(back.value().raw);
    REQUIRE(restored.ok());
    CHECK(restored.value().hash() == replica.hash());
    CHECK(restored.value().to_bytes() == contents.raw);
  }
  CHECK(with_columns >= commands.size() - 3);  // all but the states before the first mesh
  const SnapshotContents last{master.last_seq(), master.hash(), final_bytes};
  CHECK(encode_snapshot(last, 1, sections).size() * 3 < encode_snapshot(last, 1, cuts).size() * 2);
}

}  // namespace imc::replica
