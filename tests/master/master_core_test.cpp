// MasterCore: the scripted session end to end (eight replicas with random batching
// and byte splits end identical), determinism of the command log, corruption of each
// kind caught at the next command and resynced from MasterCore::snapshot().
#include "master/master_core.h"

#include <doctest/doctest.h>

#include <map>
#include <random>

#include "master/master_replay.h"
#include "mesh/ply_meta.h"
#include "mesh/validate.h"
#include "protocol/frame.h"
#include "replica/corruption.h"
#include "replica/replica_core.h"
#include "room/palette.h"
#include "tests/master/input_script.h"

namespace imc::master {
namespace {

using namespace protocol;

struct Run {
  MasterCore master;
  std::vector<Command> sent;
  Run() {
    for (const InputFrame& f : testing::scripted_session()) {
      for (Command& c : master.on_input(f)) sent.push_back(std::move(c));
      for (const std::string& line : master.take_log()) MESSAGE(line);
    }
  }
};

const Run& run() {
  static const Run r;
  return r;
}

std::map<std::string, int> count_commands(const std::vector<Command>& commands) {
  std::map<std::string, int> n;
  for (const Command& c : commands) {
    std::string name(command_name(c));
    if (const auto* a = std::get_if<Action>(&c)) {
      // Paint ACTIONs carry an opacity; drag and pipe strokes none.
      name += a->sculpt != SculptDirection::none ? ":sculpt"
              : a->strength > 0                  ? ":paint"
                                                 : ":stroke";
    }
    ++n[name];
  }
  return n;
}

TEST_CASE("master core: the scripted session makes every kind of command, logged as a hash chain") {
  const Run& r = run();
  const auto n = count_commands(r.sent);
  CHECK(n.at("CREATE") == 3 + 1);  // landscape at start, sphere, landscape, pipes
  CHECK(n.at("ACTION:stroke") > 20);
  CHECK(n.at("ACTION:sculpt") > 20);
  CHECK(n.at("ACTION:paint") > 5);
  CHECK(n.at("SET_EDIT_MODE") >= 2);
  CHECK(n.at("HIGHLIGHT") >= 8);
  CHECK(n.at("SELECT") == 4);
  CHECK(n.at("SET_CURSOR_RADIUS") == 3);  // the start radius is the default: not sent
  CHECK(n.at("MESSAGE") >= 5);
  const record::CommandLog& log = r.master.log();
  CHECK(log.entries.size() == r.sent.size());
  CHECK(log.last_seq() == r.sent.size());
  CHECK(log.last_hash() == r.master.scene().hash());
  CHECK(log.initial_hash == replica::Scene{}.hash());
  CHECK(record::check_chain(log).ok());
  // Pipe 1 was extended by the second stroke, pipe 2 is new.
  const auto& pipes = r.master.scene().state().pipes.set.pipes;
  REQUIRE(pipes.size() == 2);
  CHECK(pipes[0].centreline.size() > 8);
  CHECK(pipes[1].centreline.size() > 3);
  CHECK(mesh::validate(r.master.scene().mesh()).ok());
  CHECK(r.master.scene().hash() == r.master.scene().full_hash());
}

TEST_CASE("master core: each sculpt and paint press opens one edit with its first ACTION") {
  const Run& r = run();
  int sculpt_begin = 0, sculpt_move = 0, paint_begin = 0, paint_move = 0;
  for (const Command& c : r.sent) {
    const auto* a = std::get_if<Action>(&c);
    if (a == nullptr || (a->sculpt == SculptDirection::none && !(a->strength > 0))) continue;
    const bool sculpt = a->sculpt != SculptDirection::none;
    CHECK((a->phase == DragPhase::begin || a->phase == DragPhase::move));
    (a->phase == DragPhase::begin ? (sculpt ? sculpt_begin : paint_begin)
                                  : (sculpt ? sculpt_move : paint_move))++;
  }
  CHECK(sculpt_begin >= 2);
  CHECK(sculpt_move > 10 * sculpt_begin / 2);
  CHECK(paint_begin >= 1);
  CHECK(paint_move > paint_begin);
  // Every press and stroke is one edit of the history (plus the start's quality, colour
  // and landscape and the three modeller changes).
  const auto edits = r.master.scene().history().undo_edits();
  int strokes = 0;
  for (const Command& c : r.sent) {
    const auto* a = std::get_if<Action>(&c);
    strokes += a != nullptr && a->phase == DragPhase::begin;
  }
  CHECK(edits.size() <= static_cast<std::size_t>(strokes + 6));
  CHECK(edits.size() >= static_cast<std::size_t>(strokes));
}

TEST_CASE("master core: the undo and redo tools send UNDO and REDO; the Scene says what they did") {
  MasterCore m;
  (void)m.start();  // quality, colour and the landscape: three edits
  const auto sphere = m.use_tool(room::ToolId::blob_sphere);
  auto undo = m.use_tool(room::ToolId::undo);
  REQUIRE(undo.size() == 2);
  CHECK(std::holds_alternative<ToolSelect>(undo[0]));
  CHECK(std::holds_alternative<Undo>(undo[1]));
  CHECK(m.scene().state().info.text == "Undo: modeller");
  CHECK(m.scene().creation().kind == ModellerKind::landscape);
  for (const char* text : {"Undo: modeller", "Undo: colour", "Undo: quality", "Nothing to undo"}) {
    (void)m.use_tool(room::ToolId::undo);
    CHECK(m.scene().state().info.text == text);
  }
  CHECK(m.scene().document_hash() == replica::Scene{}.document_hash());
  auto redo = m.use_tool(room::ToolId::redo);
  REQUIRE(redo.size() == 2);
  CHECK(std::holds_alternative<Redo>(redo[1]));
  CHECK(m.scene().state().info.text == "Redo: quality");
  for (int i = 0; i < 3; ++i) (void)m.use_tool(room::ToolId::redo);
  CHECK(m.scene().state().info.text == "Redo: modeller");
  CHECK(m.scene().creation().kind == ModellerKind::blob);
  (void)m.use_tool(room::ToolId::redo);
  CHECK(m.scene().state().info.text == "Nothing to redo");
  CHECK(record::check_chain(m.log()).ok());
  // A replica applying the log ends identical, history and all.
  replica::Scene replica;
  for (const auto& e : m.log().entries) REQUIRE(replica.apply(e.command).ok());
  CHECK(replica.hash() == m.scene().hash());
  CHECK(sphere.size() >= 2);
}

TEST_CASE(
    "colours: the start landscape is grass; blobs paint RGB, landscapes the nearest material") {
  MasterCore m;
  (void)m.start();
  const mesh::Mesh& land = m.scene().mesh();
  for (std::uint32_t i = 0; i < land.vertex_slots(); ++i)
    if (!land.is_deleted(mesh::VertexId(i)))
      REQUIRE(land.color(mesh::VertexId(i)) == glm::vec4(0, 1, 0, 0));  // grass weights
  CHECK(m.scene().state().color == room::kPalette[1].rgb);              // grass, as RGB

  const DVec3 blob_eyes{0.0, 1.5, 0.7}, blob_hand{0.0, 1.3, 0.3};
  testing::InputScript s(blob_eyes, blob_hand);
  s.hold(0.2).click_tool(room::ToolId::blob_sphere, blob_hand);
  std::vector<Command> sent;
  auto feed = [&](const std::vector<InputFrame>& frames) {
    for (const InputFrame& f : frames)
      for (Command& c : m.on_input(f)) sent.push_back(std::move(c));
  };
  feed(s.frames());
  (void)m.use_tool(static_cast<room::ToolId>(18));  // colour red: paint mode too
  CHECK(m.scene().state().color == room::kPalette[4].rgb);
  CHECK(m.scene().state().edit_mode == EditMode::paint);
  testing::InputScript press({0.0, 1.5, 0.7}, blob_hand);
  press.hold(0.1).trigger(true).move({-0.05, 1.3, 0.3}, 0.3).trigger(false);
  sent.clear();
  feed(press.frames());
  int painted = 0;
  for (const Command& c : sent)
    if (const auto* a = std::get_if<Action>(&c); a != nullptr && a->strength > 0) {
      CHECK(a->color == room::kPalette[4].rgb);
      ++painted;
    }
  CHECK(painted > 0);

  (void)m.use_tool(room::ToolId::landscape);
  CHECK(m.scene().state().color == room::kPalette[4].rgb);  // the choice outlives the modeller
  (void)m.use_tool(room::ToolId::paint_mode);
  const DVec3 land_eyes{0.2, 1.7, 0.8}, land_hand{0.2, 1.0, 0.2};
  testing::InputScript lpress(land_eyes, land_hand);
  lpress.hold(0.1).trigger(true).move({0.25, 1.0, 0.2}, 0.3).trigger(false);
  sent.clear();
  feed(lpress.frames());
  painted = 0;
  for (const Command& c : sent)
    if (const auto* a = std::get_if<Action>(&c); a != nullptr && a->strength > 0) {
      CHECK(a->color == Rgba{0, 0, 1, 0});  // red is nearest to rock
      ++painted;
    }
  CHECK(painted > 0);
}

TEST_CASE("colours: the previous and next colour tools step through the sixteen, wrapping") {
  MasterCore m;
  (void)m.start();  // grass (palette 1)
  auto next = m.use_tool(room::ToolId::colour_next);
  REQUIRE(next.size() == 4);
  REQUIRE(std::holds_alternative<SetColor>(next[0]));
  CHECK(std::get<SetColor>(next[0]).color == room::kPalette[2].rgb);
  CHECK(std::holds_alternative<SetEditMode>(next[1]));
  CHECK(std::get<ToolSelect>(next[2]).tool_id == std::uint32_t(room::ToolId::colour_next));
  CHECK(m.scene().state().info.text == "Colour: rock");
  (void)m.use_tool(room::ToolId::colour_previous);
  (void)m.use_tool(room::ToolId::colour_previous);
  CHECK(m.scene().state().info.text == "Colour: sand");
  (void)m.use_tool(room::ToolId::colour_previous);  // wraps to the last
  CHECK(m.scene().state().color == room::kPalette[15].rgb);
  CHECK(m.scene().state().info.text == "Colour: white");
  (void)m.use_tool(room::ToolId::colour_next);
  CHECK(m.scene().state().color == room::kPalette[0].rgb);
  // The undo history takes a step back like any colour.
  (void)m.use_tool(room::ToolId::undo);
  CHECK(m.scene().state().color == room::kPalette[15].rgb);
}

TEST_CASE("master core: the same input frames give the identical command log") {
  const Run& a = run();
  Run b;
  const auto& ea = a.master.log().entries;
  const auto& eb = b.master.log().entries;
  for (std::size_t i = 0; i < std::min(ea.size(), eb.size()); ++i) {
    if (!(ea[i] == eb[i])) {
      FAIL_CHECK("first difference at entry " << i << " " << command_name(ea[i].command));
      break;
    }
  }
  CHECK(b.master.log() == a.master.log());
  CHECK(b.master.scene().hash() == a.master.scene().hash());
}

TEST_CASE("master core: eight replicas fed random batches and random byte splits end identical") {
  const Run& r = run();
  Bytes stream;
  for (const Command& c : r.sent) {
    const Bytes f = encode_frame(c);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    std::mt19937_64 rng(seed);
    replica::ReplicaCore replica;
    std::size_t at = 0;
    while (at < stream.size()) {
      const std::size_t n = std::min<std::size_t>(stream.size() - at, rng() % 400);
      REQUIRE(replica.receive_bytes(std::span(stream).subspan(at, n)).ok());
      at += n;
      if (rng() % 3 == 0) replica.drain();
    }
    replica.drain();
    for (const std::string& line : replica.take_log()) MESSAGE(line);
    CHECK(replica.counters().applied == r.sent.size());
    CHECK(replica.counters().rejected == 0);
    CHECK(replica.scene().hash() == r.master.scene().hash());
  }
}

TEST_CASE(
    "master core: a corrupted replica rejects the very next command and resyncs from the master's "
    "snapshot") {
  const Run& r = run();
  const std::vector<replica::CorruptionKind> kinds = {
      replica::CorruptionKind::vertex,     replica::CorruptionKind::colour,
      replica::CorruptionKind::freelist,   replica::CorruptionKind::radius,
      replica::CorruptionKind::far_vertex, replica::CorruptionKind::edit_mode,
      replica::CorruptionKind::drag,       replica::CorruptionKind::info};
  std::mt19937_64 rng(99);
  for (replica::CorruptionKind kind : kinds) {
    CAPTURE(replica::corruption_name(kind));
    // A point in the blob session (mesh exists) chosen by the seeded generator.
    const std::uint64_t at = 40 + rng() % 200;
    CAPTURE(at);
    // The master replays its log; the replica lags behind by up to three commands.
    MasterCore master;
    replica::ReplicaCore replica;
    std::optional<replica::Rejection> first;
    const auto frames = testing::scripted_session();
    for (const InputFrame& f : frames) {
      for (const Command& c : master.on_input(f)) {
        replica.receive(c);
        replica.drain();
        if (sequence_number(c) == at) {
          REQUIRE(replica::corrupt(replica.mutable_scene_for_corruption(), kind, at).ok());
        }
        if (auto rej = replica.take_last_rejection(); rej && !first) first = rej;
        for (const Command& m : replica.take_outbox()) {
          if (std::holds_alternative<SnapshotRequest>(m))
            replica.receive(Snapshot{master.snapshot()});
        }
      }
    }
    replica.drain();
    REQUIRE(first.has_value());
    CHECK(first->seq == at + 1);
    CHECK(replica.counters().rejected == 1);
    CHECK(replica.counters().resyncs == 1);
    CHECK(replica.scene().hash() == r.master.scene().hash());
  }
}

TEST_CASE(
    "master core: submit applies GUI commands through the same path and refuses session commands") {
  MasterCore m;
  m.start();
  const std::uint64_t seq = m.last_seq();
  auto c = m.submit(Reset{});
  REQUIRE(c.ok());
  CHECK(sequence_number(c.value()) == seq + 1);
  CHECK(m.log().last_hash() == m.scene().hash());
  auto chat =
      m.submit(InfoMessage{.text = "hi from the GUI", .color = {1, 1, 1, 1}, .duration_ms = 1000});
  REQUIRE(chat.ok());
  CHECK(m.scene().state().info.text == "hi from the GUI");
  // Menu entries act like the tool models.
  const auto menu = m.use_tool(room::ToolId::pipes);
  CHECK(m.scene().creation().kind == ModellerKind::pipes);
  CHECK(std::holds_alternative<ToolSelect>(menu.front()));
  CHECK(m.use_tool(room::ToolId::count).empty());
  m.use_tool(room::ToolId::save);
  CHECK(m.take_save_requests().at(0).tool == "pipes");
  auto bad = m.submit(Hello{});
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message() == "submit: command: expected a replicated command, got HELLO");
}

TEST_CASE("master core: a save is an IMC object PLY: kind, exact colours, the pipe skeleton") {
  MasterCore m;
  (void)m.start();
  m.use_tool(room::ToolId::save);  // the start landscape: grass weights, exactly
  auto land = mesh::read_imc_ply(m.take_save_requests().at(0).ply_bytes, "land.ply");
  REQUIRE_MESSAGE(land.ok(), land.error().message());
  REQUIRE(land.value().meta.has_value());
  CHECK(land.value().meta->kind == mesh::ObjectKind::landscape);
  CHECK(land.value().meta->transform == mesh::ObjectTransform{});
  CHECK(land.value().data.colors.front() == glm::vec4(0, 1, 0, 0));
  CHECK(land.value().data.positions == mesh::mesh_to_data(m.scene().mesh()).positions);

  // Pipes: a stroke, then a save; the skeleton comes back with the file's vertex indices.
  (void)m.use_tool(room::ToolId::pipes);
  testing::InputScript s({0.0, 1.5, 0.7}, {0.0, 1.3, 0.3});
  s.hold(0.1).trigger(true).move({0.3, 1.3, -0.2}, 0.6).trigger(false).hold(0.1);
  for (const InputFrame& f : s.frames()) (void)m.on_input(f);
  REQUIRE_FALSE(m.scene().state().pipes.set.pipes.empty());
  m.use_tool(room::ToolId::save);
  auto pipes = mesh::read_imc_ply(m.take_save_requests().at(0).ply_bytes, "pipes.ply");
  REQUIRE_MESSAGE(pipes.ok(), pipes.error().message());
  CHECK(pipes.value().meta->kind == mesh::ObjectKind::pipes);
  const auto& want = m.scene().state().pipes.set.pipes;
  const auto& got = pipes.value().meta->pipes.pipes;
  REQUIRE(got.size() == want.size());
  CHECK(got[0].centreline == want[0].centreline);
  CHECK(got[0].color == want[0].color);
  CHECK(got[0].back.ring.size() == want[0].back.ring.size());
}

TEST_CASE("master core: saving and loading one of the recent saves") {
  MasterCore m;
  m.start();
  testing::InputScript s({0.0, 1.5, 0.7}, {0.0, 1.3, 0.3});
  s.click_tool(room::ToolId::blob_cube, {0.0, 1.3, 0.3})
      .click_tool(room::ToolId::save, {0.0, 1.3, 0.3});
  std::vector<Command> saving;
  for (const InputFrame& f : s.frames()) {
    for (Command& c : m.on_input(f)) saving.push_back(std::move(c));
  }
  auto saves = m.take_save_requests();
  REQUIRE(saves.size() == 1);
  CHECK(saves[0].tool == "blob");
  // The save is replicated as MESH_SAVED (no mesh bytes): the Scene's gallery lists it.
  const auto saved = std::find_if(saving.begin(), saving.end(), [](const Command& c) {
    return std::holds_alternative<MeshSaved>(c);
  });
  REQUIRE(saved != saving.end());
  CHECK(std::get<MeshSaved>(*saved).name == "blob 1");
  REQUIRE(m.scene().state().gallery.size() == 1);
  CHECK(m.scene().state().gallery[0].name == "blob 1");
  CHECK(m.scene().state().gallery[0].seq == sequence_number(*saved));
  m.use_tool(room::ToolId::save);
  REQUIRE(m.scene().state().gallery.size() == 2);
  CHECK(m.scene().state().gallery[0].name == "blob 2");
  CHECK(m.take_save_requests().size() == 1);
  CHECK(saves[0].ply_bytes.rfind("ply\n", 0) == 0);
  CHECK(save_file_name({2026, 12, 12, 7, 5, 9}, saves[0].tool) == "imc-20261212-070509-blob.ply");
  const std::uint32_t faces = m.scene().mesh().face_count();
  m.set_recent_saves({SavedMesh{"imc-20261212-070509-blob.ply", MeshFormat::ply,
                                Bytes(saves[0].ply_bytes.begin(), saves[0].ply_bytes.end())}});
  testing::InputScript l({0.0, 1.5, 0.7}, {0.0, 1.3, 0.3});
  l.click_tool(room::ToolId::landscape, {0.0, 1.3, 0.3})
      .click_tool(static_cast<room::ToolId>(19), {0.0, 1.3, 0.3});
  std::vector<Command> sent;
  for (InputFrame f : l.frames()) {
    f.timestamp_us += 60'000'000;
    for (Command& c : m.on_input(f)) sent.push_back(std::move(c));
  }
  const auto load = std::find_if(sent.begin(), sent.end(), [](const Command& c) {
    return std::holds_alternative<LoadMesh>(c);
  });
  REQUIRE(load != sent.end());
  CHECK(std::get<LoadMesh>(*load).name == "imc-20261212-070509-blob.ply");
  CHECK(m.scene().creation().shape == BlobShape::imported);
  CHECK(m.scene().mesh().face_count() == faces);
  // The file bytes are part of the creation record: all three hashes still agree.
  CHECK(m.scene().creation().mesh_bytes.size() == saves[0].ply_bytes.size());
  CHECK(m.scene().hash() == m.scene().full_hash());
  CHECK(m.scene().hash() == replica::Scene::hash_of_bytes(m.scene().to_bytes()).value());
}

TEST_CASE(
    "input: the last good pose is held through tracking gaps; joystick markers become buttons") {
  InputAssembler in;
  TrackingFrame f;
  f.glasses = TrackedPose{{0.1, 1.6, 0.5}, {1, 0, 0, 0}};
  f.joystick = TrackedPose{{0.2, 1.2, 0.1}, {1, 0, 0, 0}};
  f.buttons = JoystickButtons{0.8, true, false, false, true};
  const InputFrame a = in.from_tracking(f, 1000);
  CHECK(a.timestamp_us == 1000);
  CHECK(a.glasses_tracked);
  CHECK(a.buttons.trigger_pressed());
  CHECK(a.buttons.cursor_down);
  TrackingFrame gap;
  gap.glasses = TrackedPose{{0.0, 1.7, 0.5}, {1, 0, 0, 0}};
  const InputFrame b = in.from_tracking(gap, 1020);
  CHECK(b.joystick.position == a.joystick.position);
  CHECK_FALSE(b.joystick_tracked);
  CHECK(b.glasses.position == DVec3{0.0, 1.7, 0.5});
  CHECK_FALSE(b.buttons.trigger_pressed());  // absent markers read as released
  in.set_joystick(JoystickSample{Buttons{1.0, false, true, false, false}});
  const InputFrame c = in.from_tracking(f, 1040);
  CHECK(c.buttons.cursor_up);
  CHECK_FALSE(c.buttons.pull_out);  // the real joystick replaces the markers
}

TEST_CASE("tools: fixed positions with gaps wider than twice the pick radius") {
  const auto tools = room::tool_shelf();
  REQUIRE(tools.size() == static_cast<std::size_t>(room::ToolId::count));
  for (std::size_t i = 0; i < tools.size(); ++i) {
    CHECK(static_cast<std::size_t>(tools[i].id) == i);
    CHECK(tool_near(tools[i].position) == tools[i].id);
    for (std::size_t j = i + 1; j < tools.size(); ++j) {
      const DVec3 a = tools[i].position, b = tools[j].position;
      const double d2 = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                        (a[2] - b[2]) * (a[2] - b[2]);
      CHECK(d2 > 4 * kToolPickRadiusM * kToolPickRadiusM);
    }
    // Editing tools on the left wall, modelling tools on the right (thesis Figure 2.11).
  }
  CHECK(room::tool(room::ToolId::sculpt_mode).position[0] < 0);
  CHECK(room::tool(room::ToolId::blob_sphere).position[0] > 0);
  CHECK_FALSE(tool_near({0.0, 1.2, 0.0}).has_value());
}

}  // namespace
}  // namespace imc::master

namespace imc::master {
namespace {

Command sphere_command() {
  Create c;
  c.kind = ModellerKind::blob;
  c.shape = BlobShape::sphere;
  c.centre = {0.0f, 1.1f, -0.3f};
  c.size_m = 0.3f;
  return c;
}

std::uint32_t pick_with(MasterCore& m, DVec3 eyes, DVec3 hand, DQuat rotation, std::uint64_t t_us) {
  InputFrame f;
  f.timestamp_us = t_us;
  f.glasses.position = eyes;
  f.joystick.position = hand;
  f.joystick.rotation = rotation;
  m.on_input(f);
  return m.picked_vertex();
}

TEST_CASE("cursor: the eye line and the joystick rotation pick the vertex the user points at") {
  MasterOptions eye;
  MasterOptions rot;
  rot.cursor_mode = CursorMode::joystick_rotation;
  for (const MasterOptions& o : {eye, rot}) {
    MasterCore m(o);
    m.start();
    REQUIRE(m.submit(sphere_command()).ok());
    // Straight at the sphere's front (centre (0, 1.1, -0.3), radius 0.3): from the
    // eyes through the hand, or along the hand's -z with the identity rotation.
    const std::uint32_t v = pick_with(m, {0.0, 1.1, 1.0}, {0.0, 1.1, 0.5}, {1, 0, 0, 0}, 1000);
    REQUIRE(v != protocol::kNoVertex);
    const glm::vec3 p = m.scene().mesh().position(mesh::VertexId(v));
    CHECK(p.z > -0.05f);  // on the side facing the user
    CHECK(std::abs(p.y - 1.1f) < 0.08f);
    CHECK(m.cursor_position() == protocol::Vec3{p.x, p.y, p.z});
  }
  // Rotation mode: the wand turned 90 degrees about +y points along -x; held beside the
  // sphere's +x side it picks a vertex there, whatever the eyes do.
  MasterCore m(rot);
  m.start();
  REQUIRE(m.submit(sphere_command()).ok());
  const double s = 0.70710678118654752;
  const std::uint32_t v = pick_with(m, {0.0, 1.1, 1.0}, {0.3, 1.1, -0.3}, {s, 0, s, 0}, 1000);
  REQUIRE(v != protocol::kNoVertex);
  CHECK(m.scene().mesh().position(mesh::VertexId(v)).x > 0.2f);
}

TEST_CASE(
    "master core: await_button shows a fixed message until a button is pressed, and the press is "
    "no action") {
  MasterOptions o;
  o.await_button = true;
  MasterCore m(o);
  const auto start = m.start();
  CHECK(m.scene().state().info.fixed);
  CHECK(m.scene().state().info.text == "Press a button on the joystick");
  InputFrame f;
  f.timestamp_us = 10;
  f.joystick.position = {0.2, 1.0, 0.2};
  f.glasses.position = {0.2, 1.7, 0.8};
  CHECK(m.on_input(f).empty());
  f.timestamp_us = 20;
  f.buttons.pull_out = true;
  const auto out = m.on_input(f);
  CHECK_FALSE(m.scene().state().info.fixed);
  CHECK(m.scene().state().info.text == o.welcome_text);
  for (const Command& c : out) CHECK_FALSE(std::holds_alternative<Action>(c));
  f.timestamp_us = 40;
  bool sculpted = false;
  for (const Command& c : m.on_input(f)) sculpted = sculpted || std::holds_alternative<Action>(c);
  CHECK_FALSE(sculpted);  // still the adopting press: released first
  f.timestamp_us = 60;
  f.buttons.pull_out = false;
  m.on_input(f);
  f.timestamp_us = 80;
  f.buttons.pull_out = true;
  m.on_input(f);
  f.timestamp_us = 100;
  for (const Command& c : m.on_input(f)) sculpted = sculpted || std::holds_alternative<Action>(c);
  CHECK(sculpted);
}

}  // namespace
}  // namespace imc::master

namespace imc::master {
namespace {

TEST_CASE("surface cursor: shown where the ray meets the surface, near the picked vertex") {
  MasterOptions on;
  on.surface_cursor = true;
  MasterCore vertex_cursor;
  MasterCore surface(on);
  for (MasterCore* m : {&vertex_cursor, &surface}) {
    m->start();
    REQUIRE(m->submit(sphere_command()).ok());
  }
  // Sweep the hand across the sphere's front: the picked vertex (and so every ACTION)
  // is the same; the shown cursor lies on the sphere within the cursor radius of it
  // and, unlike the vertex, moves with every step.
  int moved = 0;
  protocol::Vec3 last{};
  for (int i = 0; i < 20; ++i) {
    const DVec3 hand{-0.05 + 0.005 * i, 1.1, 0.5};
    const auto t = static_cast<std::uint64_t>(1000 + 20000 * i);
    const std::uint32_t a = pick_with(vertex_cursor, {0.0, 1.1, 1.0}, hand, {1, 0, 0, 0}, t);
    const std::uint32_t b = pick_with(surface, {0.0, 1.1, 1.0}, hand, {1, 0, 0, 0}, t);
    REQUIRE(a == b);
    REQUIRE(a != protocol::kNoVertex);
    const protocol::Vec3 c = surface.cursor_position();
    const glm::vec3 v = surface.scene().mesh().position(mesh::VertexId(a));
    const glm::vec3 d(c[0] - v.x, c[1] - v.y, c[2] - v.z);
    CHECK(glm::length(d) <= surface.scene().state().cursor_radius_m);
    const glm::vec3 from_centre(c[0], c[1] - 1.1f, c[2] + 0.3f);
    CHECK(std::abs(glm::length(from_centre) - 0.3f) < 0.01f);  // on the (faceted) sphere
    if (i > 0 && !(c == last)) ++moved;
    last = c;
  }
  CHECK(moved == 19);
  CHECK(vertex_cursor.log().entries.size() == surface.log().entries.size());
  for (std::size_t i = 0; i < surface.log().entries.size(); ++i)
    CHECK(vertex_cursor.log().entries[i].post_hash == surface.log().entries[i].post_hash);
}

TEST_CASE("the input settings travel through the capture info") {
  MasterOptions o;
  o.input_filter = {.enabled = true,
                    .min_cutoff_hz = 0.2,
                    .beta_s_per_m = 9.0,
                    .d_cutoff_hz = 1.5,
                    .speed_floor_m_per_s = 0.05};
  o.surface_cursor = true;
  o.tool_selection = ToolSelection::point;
  o.cursor_mode = CursorMode::joystick_rotation;
  o.scene_mode = true;
  o.load_as_saved = true;
  record::CaptureInfo info;
  record_input_settings(o, info);
  const MasterOptions back = master_options_for(info);
  CHECK(back.input_filter == o.input_filter);
  CHECK(back.surface_cursor);
  CHECK(back.tool_selection == ToolSelection::point);
  CHECK(back.cursor_mode == CursorMode::joystick_rotation);
  CHECK(back.scene_mode);
  CHECK(back.load_as_saved);
  // A capture without them (older than version 4) replays unfiltered, by touch.
  const MasterOptions old = master_options_for(record::CaptureInfo{});
  CHECK_FALSE(old.input_filter.enabled);
  CHECK_FALSE(old.surface_cursor);
  CHECK(old.tool_selection == ToolSelection::touch);
  CHECK_FALSE(old.load_as_saved);
}

TEST_CASE("the filter runs before the picking: tremor does not make the vertex jump") {
  auto changes_with = [](bool filter) {
    MasterOptions o;
    o.input_filter.enabled = filter;
    MasterCore m(o);
    m.start();
    REQUIRE(m.submit(sphere_command()).ok());
    std::uint32_t first = protocol::kNoVertex;
    int changes = 0;
    for (int i = 0; i < 200; ++i) {
      const double wobble = (i % 2 ? 1.0 : -1.0) * 0.012;  // 12 mm alternating
      const std::uint32_t v = pick_with(m, {0.0, 1.1, 1.0}, {0.011 + wobble, 1.1 + wobble, 0.5},
                                        {1, 0, 0, 0}, static_cast<std::uint64_t>(20000 * (i + 1)));
      if (i == 100) first = v;
      if (i > 100 && v != first) ++changes;
    }
    return changes;
  };
  CHECK(changes_with(false) >= 40);
  CHECK(changes_with(true) == 0);
}

}  // namespace
}  // namespace imc::master

namespace imc::master {
namespace {

TEST_CASE("landscape cursor: the minimum radius always reaches a neighbour vertex") {
  const float r_min = landscape_min_radius(0.04f, 4.0f / 3.0f);
  CHECK(r_min == doctest::Approx(0.0587).epsilon(0.001));
  auto shrink = [](bool cover) {
    MasterOptions o;
    o.landscape_cover_min = cover;
    MasterCore m(o);
    m.start();  // the default landscape
    for (int i = 0; i < 12; ++i) (void)m.use_tool(room::ToolId::cursor_smaller);
    return m.scene().state().cursor_radius_m;
  };
  CHECK(shrink(false) == doctest::Approx(0.03f));  // old captures: 3 cm
  const float r = [&] {
    MasterOptions o;
    o.landscape_cover_min = true;
    MasterCore m(o);
    m.start();
    for (int i = 0; i < 12; ++i) (void)m.use_tool(room::ToolId::cursor_smaller);
    const float got = m.scene().state().cursor_radius_m;
    // Every live vertex of the landscape has another within the radius.
    const mesh::Mesh& mesh = m.scene().mesh();
    int alone = 0;
    for (std::uint32_t i = 0; i < mesh.vertex_slots(); ++i) {
      const mesh::VertexId v(i);
      if (!mesh.is_live(v)) continue;
      bool near = false;
      mesh.for_each_outgoing(v, [&](mesh::HalfEdgeId h) {
        const glm::vec3 d = mesh.position(mesh.target(h)) - mesh.position(v);
        near = near || glm::length(d) < got;
      });
      alone += near ? 0 : 1;
    }
    CHECK(alone == 0);
    // Blobs keep the plain minimum.
    (void)m.use_tool(room::ToolId::blob_sphere);
    for (int i = 0; i < 6; ++i) (void)m.use_tool(room::ToolId::cursor_smaller);
    CHECK(m.scene().state().cursor_radius_m == doctest::Approx(0.03f));
    // Back to a landscape: the radius grows to the landscape minimum.
    (void)m.use_tool(room::ToolId::landscape);
    CHECK(m.scene().state().cursor_radius_m == doctest::Approx(got));
    return got;
  }();
  CHECK(r == doctest::Approx(r_min));
}

}  // namespace
}  // namespace imc::master
