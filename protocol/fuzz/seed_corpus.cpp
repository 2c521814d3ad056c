// Writes the fuzzers' seed corpora from real encoded messages:
//   imc-fuzz-seeds OUT_DIR -> OUT_DIR/{command,frame,snapshot,sync_buffer,tracking}/seed-NNN
// Run by ctest before the fuzzers (protocol/fuzz/CMakeLists.txt). Not replicated.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <xxhash.h>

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
          SetQuality{10, 0.02f},
          Reset{11},
          SetCursorRadius{12, 0.1f},
          MeshSaved{12, "landscape 1"},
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
  return 0;
}
