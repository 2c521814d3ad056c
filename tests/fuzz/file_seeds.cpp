// Writes the file fuzzers' generated seeds with the real writers:
//   imc-fuzz-file-seeds OUT_DIR -> OUT_DIR/{capture,command_log}/seed-N
// (the PLY, OBJ and config seeds are the bundled files, copied by CMake). Run by ctest
// before the fuzzers (tests/fuzz/CMakeLists.txt).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "record/capture.h"
#include "record/command_log.h"

using namespace imc;

namespace {

void write(const std::filesystem::path& dir, int n, const protocol::Bytes& bytes) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / ("seed-" + std::to_string(n)), std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

record::Capture capture(int events) {
  record::Capture c;
  c.info.session_name = "fuzz";
  c.info.source = "imc-fuzz-file-seeds";
  c.info.config_toml = "[tracking]\nrate_hz = 50\n";
  c.info.start_utc = "2026-12-17T12:00:00Z";
  c.info.scene_mode = true;
  c.info.load_as_saved = true;
  for (int i = 0; i < events; ++i) {
    const std::uint64_t t = 20'000u * static_cast<std::uint64_t>(i);
    record::InputEvent e;
    e.time_us = t;
    switch (i % 5) {
      case 0:
        e.reply = "0 " + std::to_string(i) + " 1 0.1 1.6 0.5 1 0 0 0 2 0.2 1.2 0.1 1 0 0 0\n";
        break;
      case 1:
        e.kind = record::EventKind::tracking_timeout;
        break;
      case 2:
        e.kind = record::EventKind::joystick;
        e.joystick = {0, 1, 0.5f};
        break;
      case 3:
        e = record::operator_tool_event(t, 9);
        break;
      default:
        e = record::operator_command_event(
            t, protocol::InfoMessage{.text = "hello", .color = {1, 1, 1, 1}, .duration_ms = 100});
    }
    c.events.push_back(std::move(e));
  }
  c.events.push_back(record::library_mesh_event(20'000u * static_cast<std::uint64_t>(events),
                                                protocol::MeshFormat::ply, "cube.ply",
                                                protocol::Bytes{'p', 'l', 'y', '\n'}));
  return c;
}

record::CommandLog command_log(int commands) {
  record::CommandLog log;
  log.session_name = "fuzz";
  log.initial_hash = 0x1234;
  log.keyframes.push_back(record::Keyframe{0, log.initial_hash, protocol::Bytes(64, 7)});
  std::uint64_t hash = log.initial_hash;
  for (int i = 1; i <= commands; ++i) {
    protocol::SetCursorRadius c{.seq = static_cast<std::uint64_t>(i),
                                .radius_m = 0.01f * static_cast<float>(i),
                                .pre_state_hash = hash};
    hash = hash * 31 + static_cast<std::uint64_t>(i);
    log.append(c, hash);
  }
  return log;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: imc-fuzz-file-seeds OUT_DIR\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  int n = 0;
  for (int events : {0, 3, 12})
    write(out / "capture", n++, record::encode_capture(capture(events), 4));
  n = 0;
  for (int commands : {0, 2, 9}) {
    const record::CommandLog log = command_log(commands);
    const protocol::Bytes bytes = record::encode_command_log(log);
    if (!record::read_command_log(bytes).complete()) {
      std::fprintf(stderr, "imc-fuzz-file-seeds: the command log seed does not read back\n");
      return 1;
    }
    write(out / "command_log", n++, bytes);
  }
  return 0;
}
