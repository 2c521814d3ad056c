// Writes the fuzzers' seed corpora from real encoded messages:
//   imc-fuzz-seeds OUT_DIR -> OUT_DIR/{command,frame,snapshot,sync_buffer,tracking,dtrack}/seed-NNN
// Run by ctest before the fuzzers (protocol/fuzz/CMakeLists.txt). Not replicated.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <xxhash.h>

#include "protocol/dtrack.h"
#include "protocol/dtrack_room.h"
#include "protocol/frame.h"
#include "protocol/separator.h"
#include "protocol/snapshot_blob.h"
#include "protocol/sync_buffer.h"
#include "protocol/tracking.h"

using namespace imc::protocol;

namespace {

std::vector<Command> samples() {
  Action a;
  a.seq = 42;
  a.button = 1;
  a.position = {0.25f, 1.5f, -0.75f};
  a.vertex_id = 1234;
  a.vertex_position = {0.1f, 0.2f, -0.3f};
  a.vertex_degree = 6;
  a.pre_state_hash = 0x0123456789abcdefULL;
  a.phase = DragPhase::move;
  a.sculpt = SculptDirection::inward;
  Create c;
  c.seq = 1;
  c.shape = BlobShape::imported;
  c.mesh_format = MeshFormat::ply;
  c.mesh_bytes = Bytes{'p', 'l', 'y', '\n'};
  return {ServerShutdown{1},
          ToggleDebugMesh{2},
          c,
          a,
          SetEditMode{3, EditMode::paint},
          SetSelectedPiece{4, 1},
          SetDragging{5, true},
          SetDraggingParams{6, {0, 1, 0}, true, 0.1f},
          SetInUse{7, true},
          SetColor{8, {1, 0, 0, 1}},
          LoadMesh{9, MeshFormat::obj, "cube", Bytes(700, 'v')},
          LoadMesh{9, MeshFormat::ply_object, "saved", Bytes(300, 'p')},
          SetQuality{10, 0.02f},
          Reset{11},
          SetCursorRadius{12, 0.1f},
          MeshSaved{12, "landscape 1"},
          PipeEdit{12, PipeEditOp::cut, 1, 3, 0, false, 0, 40, {0.1f, 1.2f, -0.3f}, 6, 0x77},
          PipeEdit{12, PipeEditOp::radius, 0, 0, 9, false, 0.02f, 7, {0.f, 1.f, 0.f}, 6, 0x78},
          ToolMode{13, 1},
          ToolSelect{14, 2},
          ToolHighlight{15, 2, true, {}},
          InfoMessage{16, "Select a joystick", {1, 1, 1, 1}, 2000},
          InfoTexture{17, 3, {}},
          InfoFixed{18, true},
          Hello{1, 1, "imc"},
          Welcome{1, 1, "imc", 2},
          Reject{1, "version"},
          SnapshotRequest{5},
          Snapshot{Bytes(50, 1)},
          ReplicaStatus{5, 6},
          DivergenceReport{7, {Category::modeller, 2}, {{"vertex_degree", "6", "5"}}}};
}

void write(const std::filesystem::path& dir, int n, const Bytes& bytes) {
  std::filesystem::create_directories(dir);
  char name[32];
  std::snprintf(name, sizeof name, "seed-%03d", n);
  std::ofstream(dir / name, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: imc-fuzz-seeds OUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const std::vector<Command> cmds = samples();
  int n = 0;
  Bytes stream{3};  // frame fuzzer: first byte is the chunk size
  Bytes merged{5};
  for (const Command& c : cmds) {
    write(out / "command", n, encode(c));
    Bytes one{static_cast<std::uint8_t>(n)};
    encode_frame_into(encode(c), FrameOptions{256, (n % 2) == 1, 6}, one);
    write(out / "frame", n, one);
    stream.insert(stream.end(), one.begin() + 1, one.end());
    append_segment(merged, static_cast<std::uint32_t>(n % 3), {one.data() + 1, one.size() - 1});
    ++n;
  }
  write(out / "frame", n++, stream);
  write(out / "frame", n++, merged);

  for (std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{300}, std::size_t{5000}}) {
    SnapshotContents s;
    s.seq = size;
    for (std::size_t i = 0; i < size; ++i) s.raw.push_back(static_cast<std::uint8_t>(i * 7 % 13));
    s.state_hash = XXH3_64bits(s.raw.data(), s.raw.size());
    write(out / "snapshot", static_cast<int>(size % 1000), encode_snapshot(s));
    // The same bytes as column segments (version 3, method 2): 5-byte records from 0 on.
    const std::vector<SnapshotSection> columns = {
        {0, {{4, ColumnOp::delta_index}, {1, ColumnOp::xor_prev}}}};
    write(out / "snapshot", static_cast<int>(600 + size % 997), encode_snapshot(s, 1, columns));
  }

  Bytes run;
  for (std::uint64_t seq : {1, 2, 4, 3, 3, 100, 2}) {
    SyncBuffer b;
    b.epoch = 7;
    b.sequence = seq;
    b.eye_left = {-0.03f, 1.7f, 0};
    b.eye_right = {0.03f, 1.7f, 0};
    const Bytes d = encode_sync_buffer(b);
    write(out / "sync_buffer", static_cast<int>(seq), d);
    run.insert(run.end(), d.begin(), d.end());
  }
  write(out / "sync_buffer", 999, run);

  TrackingFrame t;
  t.id = 17;
  t.glasses = TrackedPose{{0.1, 1.7, 0.2}, {1, 0, 0, 0}};
  t.joystick = TrackedPose{{0.3, 1.2, -0.4}, {0.7071, 0, 0.7071, 0}};
  t.buttons = JoystickButtons{0.5, true, false, false, true};
  t.other_markers.push_back({"extra_1", {1, 2, 3}});
  std::string lines = "\x03GET\nGET 42\n";
  if (imc::base::Result<std::string> r = write_reply(t); r.ok()) lines += r.value();
  t.id.reset();
  t.buttons.reset();
  if (imc::base::Result<std::string> r = write_reply(t); r.ok()) lines += r.value();
  write(out / "tracking", 0, Bytes(lines.begin(), lines.end()));

  // DTrack: datagrams as a DTrack2 system sends them, and as imc-tracksim --dtrack does.
  const std::vector<std::string> dtrack = {
      "fr 518169\r\nts 30331.359222\r\n6dcal 3\r\n6df2 1 1 [0 1.000 6 2][-48.603 -122.146 "
      "-389.220][0.175884 0.118374 -0.977268 0.887803 0.409816 0.209422 0.425290 -0.904455 "
      "-0.033013][5 0.00 -1.00]\r\n6d 2 [0 1.000][-475.292 -567.632 -53.704 135.5743 5.7618 "
      "-3.3069][0.993291 0.111352 0.031199 0.057393 -0.708916 0.702954 0.100393 -0.696447 "
      "-0.710551] [45 0.950][-5.026 695.186 763.716 -7.7879 -10.9331 -3.3467][0.980175 -0.032183 "
      "0.195503 0.057318 0.990587 -0.124306 -0.189662 0.133047 0.972793]\r\n3d 1 [7 1.000][1.0 "
      "2.0 3.0]\r\n",
      "fr 3823\nts 44597.741924\n6dcal 1\n6df2 1 1 [0 -1.000 8 3][0.000 0.000 0.000][0.000000 "
      "0.000000 0.000000 0.000000 0.000000 0.000000 0.000000 0.000000 0.000000][0 0.00 0.00 "
      "0.00]\n3d 0\n6dmt2 1 1 [0 -1.000 1 0.000][1.5 2.5 3.5][1 0 0 0 1 0 0 0 1][0][0.000e+00 "
      "0.000e+00 0.000e+00 0.000e+00 0.000e+00 0.000e+00]\n6dmtr 0 0\ngl 0 \nglcal 0 \n",
      "fr 4460\r\nts 38695.120802\r\nts2 1738838695 120802 005450\r\n6d 1 [0 1.000][-1309.374 "
      "-242.666 696.194 -124.0391 84.1737 -151.4170][-0.089140 0.991710 -0.092544 0.048567 "
      "0.097131 0.994086 0.994834 0.084119 -0.056822]\r\n",
      std::string("fr 12\n6df2 1 1 [0 1 40 0][1 2 3][1 0 0 0 1 0 0 0 1][-2147483648 255]\n") +
          std::string("\0\0", 2)};
  int d = 0;
  for (const std::string& text : dtrack)
    write(out / "dtrack", d++, Bytes(text.begin(), text.end()));
  DtrackMapping mapping;
  mapping.head_body = 1;
  mapping.cursor_axis = 2;
  if (auto w = write_dtrack(tracking_to_dtrack(mapping, t, 4294967295u, 86399.99)); w.ok())
    write(out / "dtrack", d++, Bytes(w.value().begin(), w.value().end()));
  return 0;
}
