// Captures (docs/capture_format.md): everything the master received in a session — the
// room configuration and quality parameter, the initial scene, the timestamped raw
// tracking replies and joystick events, and the operator's inputs from the master GUI
// in their place among them — in the chunked container of chunk_file.h.
// CaptureWriter is fed live (imc-master --record) and hands out bytes to stream; the
// reader keeps every event up to the last intact chunk and names what stopped it.
// Plain values, single-threaded, no I/O; not on the replicated path (its input side).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "protocol/command.h"
#include "record/chunk_file.h"

namespace imc::record {

inline constexpr Magic kCaptureMagic = {'I', 'M', 'C', '-', 'C', 'A', 'P', 'T'};
// Version 2 added CaptureInfo::start_utc; version 3 CaptureInfo::await_button and the
// operator events (kinds 4 and 5); version 4 the master's input settings ([input],
// [tools] selection, [joystick] cursor_mode; docs/controls.md). Versions 1 to 3 still read
// (start_utc empty, await_button false, no operator events, no input filter, touch selection).
// Version 5 (the mesh library, issue 12 item 5; scene mode, issue 14):
// CaptureInfo::gallery_after_write, the library_mesh events (kind 6) and
// CaptureInfo::scene_mode; versions 1 to 4 read with none of them.
// Version 6 (help images, issue 15 item 6): CaptureInfo::help_images; older versions
// read with it off.
// Version 7: CaptureInfo::load_as_saved (issue 14 item 3); versions 1 to 6 read it false.
// Version 8 (pipe editing, issue 15 item 4): CaptureInfo::pipe_edit and pipe_radius_m;
// versions 1 to 7 read with pipe editing off.
inline constexpr std::uint32_t kCaptureVersion = 8;
inline constexpr std::uint32_t kOldestCaptureVersion = 1;
inline constexpr std::uint32_t kInfoChunk = chunk_type("INFO");
inline constexpr std::uint32_t kSceneChunk = chunk_type("SCEN");
inline constexpr std::uint32_t kEventsChunk = chunk_type("EVTS");

struct CaptureInfo {
  std::string session_name;
  std::string source;       // how it was made, e.g. "imc-tracksim captures/blob.track"
  std::string config_toml;  // the room configuration, verbatim
  float quality_edge_length_m = 0.04f;
  std::uint32_t tracking_rate_hz = 50;
  // The session's start as UTC civil time "YYYY-MM-DDTHH:MM:SSZ" (version 2): saved
  // meshes are named from it plus the saving frame's capture time, live and in replay.
  // Empty (version 1 files, script captures): the fixed replay date 2026-01-01T00:00:00Z.
  std::string start_utc;
  // The master showed the fixed "press a button" prompt at start and ignored input until
  // a joystick button was pressed (MasterOptions::await_button; version 3).
  bool await_button = false;
  // The master's input settings (version 4; MasterOptions::input_filter, surface_cursor,
  // tool_selection). Their defaults are what older captures were recorded with.
  bool input_filter = false;
  double filter_min_cutoff_hz = 0.07;
  double filter_beta_s_per_m = 15.0;
  double filter_d_cutoff_hz = 1.0;
  double filter_speed_floor_m_per_s = 0.12;
  bool surface_cursor = false;
  std::uint8_t tool_selection = 0;   // 0 touch, 1 point (look-and-point)
  std::uint8_t cursor_mode = 0;      // 0 eye line, 1 joystick rotation ([joystick] cursor_mode)
  bool landscape_cover_min = false;  // MasterOptions::landscape_cover_min
  bool gallery_after_write = false;  // MasterOptions::gallery_after_write (version 5)
  bool scene_mode = false;           // MasterOptions::scene_mode (version 5)
  bool help_images = false;          // MasterOptions::help_images (version 6)
  bool load_as_saved = false;        // MasterOptions::load_as_saved (version 7)
  bool pipe_edit = false;            // MasterOptions::pipe_edit (version 8)
  float pipe_radius_m = 0.025f;      // MasterOptions::pipe_radius_m (version 8)
  bool operator==(const CaptureInfo&) const = default;
};

enum class EventKind : std::uint8_t {
  tracking_reply = 1,    // one raw reply line as received, including its '\n'
  tracking_timeout = 2,  // a request that got no reply within its period
  joystick = 3,          // a button or axis of a real joystick changed
  // Operator inputs that reached the master from outside the tracking stream (the
  // master GUI's menu, chat and debug-mesh toggle; version 3), in the order the master
  // applied them, each right after the event before it:
  operator_tool = 4,     // MasterCore::use_tool(tool)
  operator_command = 5,  // MasterCore::submit(command); a replicated command
  // A mesh of the library became the newest load slot (version 5): read from the
  // library at the start, or just written by a save. `command` is a LOAD_MESH (its check
  // data zero) with the file's name, format and bytes; the master offers it, sends
  // nothing for it (MasterCore::set_recent_saves).
  library_mesh = 6,
};
inline constexpr std::uint8_t kLastEventKind = 6;

struct JoystickEvent {
  std::uint8_t device = 0;  // which connected joystick (DESIGN.md §6: several may be)
  std::uint8_t button = 0;  // DESIGN.md §6 numbering: 1 trigger (axis), 2 pull out, ...
  float value = 0;          // trigger 0..1; buttons 0 released, 1 pressed
  bool operator==(const JoystickEvent&) const = default;
};

struct InputEvent {
  std::uint64_t time_us = 0;  // capture time since the session start, non-decreasing
  EventKind kind = EventKind::tracking_reply;
  std::string reply;          // tracking_reply only
  JoystickEvent joystick;     // joystick only
  std::uint32_t tool = 0;     // operator_tool only: room::ToolId's value
  protocol::Command command;  // operator_command and library_mesh only, its check data zero
  bool operator==(const InputEvent&) const = default;
};

[[nodiscard]] InputEvent operator_tool_event(std::uint64_t time_us, std::uint32_t tool);
// The command as submitted; its check data (seq, pre-state hash) is cleared, since the
// master fills it in at submit.
[[nodiscard]] InputEvent operator_command_event(std::uint64_t time_us, protocol::Command command);
// A library_mesh event for this file.
[[nodiscard]] InputEvent library_mesh_event(std::uint64_t time_us, protocol::MeshFormat format,
                                            std::string name, protocol::Bytes bytes);
[[nodiscard]] inline bool is_operator_event(const InputEvent& e) {
  return e.kind == EventKind::operator_tool || e.kind == EventKind::operator_command;
}

struct Capture {
  CaptureInfo info;
  Bytes initial_scene;  // canonical Scene bytes; empty = the master's default start scene
  std::vector<InputEvent> events;
  bool operator==(const Capture&) const = default;
};

// Chunks of at most events_per_chunk events (50 = one second at 50 Hz), so damage
// loses at most that much of the session.
class CaptureWriter {
 public:
  CaptureWriter(const CaptureInfo& info, std::span<const std::uint8_t> initial_scene,
                std::uint32_t events_per_chunk = 50);
  // Fails, recording nothing, on a time before the previous event's, a reply without
  // its final '\n', an operator command that is not replicated, or an unknown kind.
  base::Status add(const InputEvent& event);
  // Writes the pending events and the end chunk; add() fails afterwards.
  void finish();
  [[nodiscard]] const Bytes& bytes() const { return chunks_.bytes(); }
  // The bytes written since the last call (for streaming to a file).
  Bytes take_bytes() { return chunks_.take_bytes(); }

 private:
  ChunkWriter chunks_;
  CountedBatch events_;
  std::uint32_t event_chunks_ = 0;
  std::uint64_t event_count_ = 0;
  std::uint64_t last_time_us_ = 0;
  bool finished_ = false;
};

[[nodiscard]] Bytes encode_capture(const Capture& capture, std::uint32_t events_per_chunk = 50);

// What a read produced: every event of the intact chunks, and the error that stopped
// the read (none when the end chunk was reached and agreed with the content).
struct CaptureRead {
  Capture capture;
  bool has_header = false;    // INFO and SCEN were intact (without them nothing replays)
  std::uint32_t version = 0;  // the file's format version
  std::optional<base::Error> error;
  std::uint32_t intact_chunks = 0;
  [[nodiscard]] bool complete() const { return !error.has_value(); }
};
[[nodiscard]] CaptureRead read_capture(std::span<const std::uint8_t> file);

}  // namespace imc::record
