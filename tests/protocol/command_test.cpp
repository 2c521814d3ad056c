// Command codec: every command round-trips bit-exactly, and each malformed-input class
// yields its exact error text.
#include "protocol/command.h"

#include <doctest/doctest.h>

#include <bit>
#include <cstring>

using namespace imc::protocol;

namespace {

Action sample_action() {
  Action a;
  a.seq = 42;
  a.button = 1;
  a.position = {0.25f, 1.5f, -0.75f};
  a.rotation = {0.70710677f, 0.f, 0.70710677f, 0.f};
  a.radius = 0.1f;
  a.vertex_id = 1234;
  a.vertex_position = {0.1f, std::bit_cast<float>(0x3f800001u), -0.f};
  a.vertex_degree = 6;
  a.pre_state_hash = 0x0123456789abcdefULL;
  a.piece_id = 0;
  a.phase = DragPhase::move;
  a.drag_start = {0.2f, 1.4f, -0.7f};
  a.drag_displacement = {0.05f, 0.1f, -0.05f};
  a.sculpt = SculptDirection::outward;
  a.strength = 0.01f;
  a.color = {1.f, 0.5f, 0.25f, 1.f};
  return a;
}

std::vector<Command> one_of_each() {
  Create imported{7,    ModellerKind::blob, BlobShape::imported,        {0, 1, 0},
                  0.5f, MeshFormat::ply,    Bytes{'p', 'l', 'y', '\n'}, ""};
  DivergenceReport report{
      17, {Category::modeller, 2}, {{"vertex_degree", "6", "5"}, {"hash", "a", "b"}}};
  return {ServerShutdown{1},
          ToggleDebugMesh{2},
          imported,
          sample_action(),
          SetEditMode{9, EditMode::paint},
          SetSelectedPiece{10, 3},
          SetDragging{11, true},
          SetDraggingParams{12, {0, 1, 0}, true, 0.2f},
          SetInUse{13, true},
          SetColor{14, {0.1f, 0.2f, 0.3f, 1.f}},
          LoadMesh{15, MeshFormat::obj, "bunny", Bytes(300, 7)},
          SetQuality{16, 0.02f},
          Reset{17},
          SetCursorRadius{18, 0.15f},
          MeshSaved{18, "blob 1", 0x55},
          Undo{18, 0x56},
          Redo{18, 0x57},
          SetUndoLimits{18, 100, 1u << 20, 0x58},
          ObjectCommand{18,
                        ObjectOp::grab,
                        3,
                        Transform{{0.5f, 1, -0.25f}, {0.6f, 0, 0.8f, 0}, 2},
                        7,
                        {0.1f, 0.2f, 0.3f},
                        6,
                        0x59},
          PipeEdit{18, PipeEditOp::radius, 2, 1, 4, false, 0.025f, 40, {0.1f, 0.2f, 0.3f}, 6, 0x5a},
          ToolMode{19, 2},
          ToolSelect{20, 5},
          ToolHighlight{21, 5, true, {1, 0, 0, 1}},
          InfoMessage{22, "Press a button to select your joystick", {1, 1, 0, 1}, 3000},
          InfoTexture{23, 4, Bytes{0x89, 'P', 'N', 'G'}},
          InfoFixed{24, true},
          Hello{0x494d4300, 1, "imc 0.1.0 gcc"},
          Welcome{0x494d4300, 1, "imc 0.1.0 gcc", 3},
          Reject{1, "protocol version 2 not supported"},
          SnapshotRequest{99},
          Snapshot{Bytes{1, 2, 3}},
          ReplicaStatus{100, 0xfeedfacecafebeefULL},
          report};
}

std::string decode_error(const Bytes& bytes, DecodeOptions options = {}) {
  imc::base::Result<Command> r = decode(bytes, options);
  REQUIRE_FALSE(r.ok());
  return r.error().message();
}

}  // namespace

TEST_CASE("every command round-trips and the table covers every alternative") {
  const std::vector<Command> all = one_of_each();
  CHECK(all.size() == std::variant_size_v<Command>);
  for (std::size_t i = 0; i < all.size(); ++i) {
    CAPTURE(command_name(all[i]));
    CHECK(all[i].index() == i);
    imc::base::Result<Command> back = decode(encode(all[i]), Limits{});
    REQUIRE(back.ok());
    CHECK(back.value() == all[i]);
    CHECK(command_name(command_id(all[i])) == command_name(all[i]));
  }
}

TEST_CASE("ACTION keeps the exact float bits of the master's vertex, negative zero included") {
  const Action a = sample_action();
  const Bytes bytes = encode(a);
  const Action b = std::get<Action>(decode(bytes, Limits{}).value());
  for (int i = 0; i < 3; ++i) {
    CHECK(std::bit_cast<std::uint32_t>(b.vertex_position[i]) ==
          std::bit_cast<std::uint32_t>(a.vertex_position[i]));
  }
  // Layout: category, command, seq (u64 LE), pre_state_hash, button, position.x bits...
  REQUIRE(bytes.size() == 2 + 119);
  CHECK(bytes[0] == 2);
  CHECK(bytes[1] == 2);
  CHECK(bytes[2] == 42);
  CHECK(bytes[10] == 0xef);
  CHECK(bytes[17] == 0x01);
  CHECK(bytes[18] == 1);
  std::uint32_t x = 0;
  std::memcpy(&x, &bytes[19], 4);  // test host is little-endian
  CHECK(x == std::bit_cast<std::uint32_t>(0.25f));
}

TEST_CASE("server-only and replicated flags follow the direction of each command") {
  CHECK(is_server_only(Command{ServerShutdown{}}));
  CHECK(is_server_only(Command{Action{}}));
  CHECK(is_server_only(Command{Welcome{}}));
  CHECK(is_server_only(Command{Snapshot{}}));
  CHECK_FALSE(is_server_only(Command{Hello{}}));
  CHECK_FALSE(is_server_only(Command{SnapshotRequest{}}));
  CHECK_FALSE(is_server_only(Command{ReplicaStatus{}}));
  CHECK_FALSE(is_server_only(Command{DivergenceReport{}}));
  CHECK(is_replicated(Command{InfoFixed{}}));
  CHECK_FALSE(is_replicated(Command{Snapshot{}}));
  CHECK(sequence_number(Command{Reset{77}}) == 77);
  CHECK(sequence_number(Command{ReplicaStatus{5, 6}}) == 0);
}

TEST_CASE("truncated header") {
  CHECK(decode_error(Bytes{}) ==
        "command at offset 0: truncated header: need 1 bytes for category, 0 left");
  CHECK(decode_error(Bytes{2}) ==
        "command at offset 1: truncated header: need 1 bytes for command, 0 left");
}

TEST_CASE("truncated body names the command, the field and the bytes left") {
  Bytes bytes = encode(sample_action());
  // Cut inside vertex_degree: it starts at 2 + 8+8+1+12+16+4+4+12 = 67.
  bytes.resize(69);
  CHECK(decode_error(bytes, {Limits{}, Peer::server, 1000}) ==
        "ACTION at offset 1067: truncated body: need 4 bytes for vertex_degree, 2 left");
}

TEST_CASE("unknown category and unknown command") {
  CHECK(decode_error(Bytes{9, 1}, {Limits{}, Peer::server, 12}) ==
        "command at offset 12: unknown category 9");
  CHECK(decode_error(Bytes{0, 1}) == "command at offset 0: unknown category 0");
  CHECK(decode_error(Bytes{2, 77}) ==
        "command at offset 1: unknown command 77 in category MODELLER");
}

TEST_CASE("server-only command from a client is refused before its body is read") {
  DecodeOptions from_client{Limits{}, Peer::client, 0};
  CHECK(decode_error(Bytes{1, 1}, from_client) ==
        "command at offset 0: server-only command SERVER_SHUTDOWN from a client");
  CHECK(decode(encode(ReplicaStatus{1, 2}), from_client).ok());
}

TEST_CASE("string, blob and list lengths over their limits, before allocating") {
  Limits limits;
  limits.max_string_bytes = 8;
  CHECK(decode_error(encode(InfoMessage{1, "twelve chars", {}, 0}), {limits, Peer::server, 0}) ==
        "MESSAGE at offset 18: text length 12 exceeds max 8");
  // A declared length larger than the bytes present is truncation, not an allocation.
  Bytes huge{2, 9, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 100, 0, 0, 0};
  CHECK(decode_error(huge) ==
        "LOAD_MESH at offset 23: truncated body: need 100 bytes for name, 0 left");
  Bytes blob = encode(LoadMesh{1, MeshFormat::ply, "m", {}});
  blob.resize(blob.size() - 4);
  for (std::uint8_t b : {0x00, 0x00, 0x00, 0x10}) blob.push_back(b);  // 256 MiB
  CHECK(decode_error(blob) ==
        "LOAD_MESH at offset 24: bytes length 268435456 exceeds max 50331648");
  limits = Limits{};
  limits.max_list_items = 1;
  CHECK(decode_error(encode(DivergenceReport{1, {}, {{"a", "b", "c"}, {"d", "e", "f"}}}),
                     {limits, Peer::server, 0}) ==
        "DIVERGENCE_REPORT at offset 12: differences count 2 exceeds max 1");
}

TEST_CASE("every replicated command carries seq and the pre-state hash right after the header") {
  Command c = SetColor{0, {0.5f, 0.25f, 0.125f, 1.0f}};
  set_check_data(c, 42, 0x1122334455667788ull);
  CHECK(sequence_number(c) == 42);
  CHECK(pre_state_hash(c) == 0x1122334455667788ull);
  const Bytes bytes = encode(c);
  REQUIRE(bytes.size() >= 18);
  CHECK(bytes[2] == 42);
  CHECK(bytes[10] == 0x88);
  CHECK(bytes[17] == 0x11);
  auto back = decode(bytes, Limits{});
  REQUIRE(back.ok());
  CHECK(pre_state_hash(back.value()) == 0x1122334455667788ull);
  Command hello = Hello{1, 1, "x"};
  set_check_data(hello, 5, 6);  // session commands carry no check data
  CHECK(pre_state_hash(hello) == 0);
}

TEST_CASE("bad enum and bool values, trailing bytes") {
  CHECK(decode_error(Bytes{2, 3, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 7}) ==
        "SET_EDIT_MODE at offset 18: mode: expected 0..2, got 7");
  CHECK(decode_error(Bytes{2, 5, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2}) ==
        "SET_DRAGGING at offset 18: dragging: expected 0 or 1, got 2");
  Bytes bytes = encode(Reset{3});
  bytes.push_back(0);
  CHECK(decode_error(bytes) == "RESET at offset 18: 1 trailing bytes after body");
}

TEST_CASE("fixed-size commands have the sizes docs/wire/commands.md gives") {
  const std::vector<std::pair<Command, std::size_t>> sizes = {{ServerShutdown{}, 18},
                                                              {ToggleDebugMesh{}, 18},
                                                              {Action{}, 121},
                                                              {SetEditMode{}, 19},
                                                              {SetSelectedPiece{}, 22},
                                                              {SetDragging{}, 19},
                                                              {SetDraggingParams{}, 35},
                                                              {SetInUse{}, 19},
                                                              {SetColor{}, 34},
                                                              {SetQuality{}, 22},
                                                              {Reset{}, 18},
                                                              {SetCursorRadius{}, 22},
                                                              {ToolMode{}, 22},
                                                              {ToolSelect{}, 22},
                                                              {ToolHighlight{}, 39},
                                                              {InfoFixed{}, 19},
                                                              {SnapshotRequest{}, 10},
                                                              {ReplicaStatus{}, 18}};
  for (const auto& entry : sizes) {
    const Command& c = entry.first;  // a named local: clang 14 can't capture a binding
    CAPTURE(command_name(c));
    CHECK(encode(c).size() == entry.second);
  }
  // Variable parts: CREATE's mesh blob length at 37, TEXTURE's at 22, HELLO's string at 8.
  Create create;
  create.mesh_bytes = Bytes(3, 9);
  CHECK(encode(create)[37] == 3);
  CHECK(encode(InfoTexture{0, 0, Bytes(5, 1)})[22] == 5);
  CHECK(encode(Hello{0, 0, "abcd"})[8] == 4);
}

TEST_CASE("UNDO, REDO and SET_UNDO_LIMITS: MODELLER 14, 15, 16, check data and the limits") {
  const Bytes undo = encode(Undo{7, 0x1122334455667788ull});
  REQUIRE(undo.size() == 18);
  CHECK(undo[0] == 2);
  CHECK(undo[1] == 14);
  CHECK(undo[2] == 7);
  CHECK(undo[10] == 0x88);
  CHECK(encode(Redo{7, 0})[1] == 15);
  const Bytes limits = encode(SetUndoLimits{8, 300, 0x0102030405ull, 0});
  REQUIRE(limits.size() == 18 + 4 + 8);
  CHECK(limits[1] == 16);
  CHECK(limits[18] == 44);  // 300 = 0x12c
  CHECK(limits[19] == 1);
  CHECK(limits[22] == 5);
  CHECK(limits[26] == 1);
  CHECK(command_name(Command{Undo{}}) == "UNDO");
  CHECK(command_name(Command{SetUndoLimits{}}) == "SET_UNDO_LIMITS");
  Bytes cut = limits;
  cut.resize(25);
  CHECK(decode_error(cut) ==
        "SET_UNDO_LIMITS at offset 22: truncated body: need 8 bytes for max_bytes, 3 left");
  CHECK(decode_error(encode(Undo{}), DecodeOptions{Limits{}, Peer::client, 0}) ==
        "command at offset 0: server-only command UNDO from a client");
}

TEST_CASE(
    "MESH_SAVED: its name after the check data, and a length past the body is an exact error") {
  const Bytes bytes = encode(MeshSaved{9, "blob 2", 0x1122334455667788ull});
  REQUIRE(bytes.size() == 18 + 4 + 6);
  CHECK(bytes[0] == 2);
  CHECK(bytes[1] == 13);
  CHECK(bytes[18] == 6);  // u32 length of the name
  CHECK(std::string(bytes.begin() + 22, bytes.end()) == "blob 2");
  CHECK(std::get<MeshSaved>(decode(bytes, Limits{}).value()) ==
        MeshSaved{9, "blob 2", 0x1122334455667788ull});
  Bytes bad = bytes;
  bad[18] = 7;  // one byte more than there is
  CHECK(decode_error(bad) ==
        "MESH_SAVED at offset 22: truncated body: need 7 bytes for name, 6 left");
  Bytes cut = bytes;
  cut.resize(20);  // inside the length itself
  CHECK(decode_error(cut) ==
        "MESH_SAVED at offset 18: truncated body: need 4 bytes for name, 2 left");
}

TEST_CASE("PIPE_EDIT: layout, and an op or flag outside its set is named") {
  const PipeEdit e{7, PipeEditOp::shorten, 3, 2, 0, true, 0, kNoVertex, {}, 0, 0x11};
  const Bytes bytes = encode(e);
  REQUIRE(bytes.size() == 2 + 8 + 8 + 1 + 4 + 4 + 4 + 1 + 4 + 4 + 12 + 4);
  CHECK(bytes[0] == 2);
  CHECK(bytes[1] == 18);
  CHECK(bytes[18] == 2);  // op after seq and pre_state_hash
  CHECK(std::get<PipeEdit>(decode(bytes, Limits{}).value()) == e);
  Bytes bad_op = bytes;
  bad_op[18] = 4;
  CHECK(decode_error(bad_op) == "PIPE_EDIT at offset 18: op: expected 0..3, got 4");
  Bytes bad_flag = bytes;
  bad_flag[31] = 2;
  CHECK(decode_error(bad_flag) == "PIPE_EDIT at offset 31: from_front: expected 0 or 1, got 2");
  const Bytes cut(bytes.begin(), bytes.end() - 1);
  CHECK(decode_error(cut) ==
        "PIPE_EDIT at offset 52: truncated body: need 4 bytes for vertex_degree, 3 left");
}
