// The room and session configuration (DESIGN.md §7) as plain values.
// Parsed from TOML by config_file.cpp; programs hand the parts each layer needs
// down as values. Not on the replicated path itself: values that shape results
// (the quality parameter) enter the Scene through commands.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"

namespace imc::config {

using Vec3 = std::array<double, 3>;

enum class Eye { left, right };

// One projection screen, given by three of its corners in room coordinates
// (metres; origin at the floor centre, +y up, +x right, -z towards the front wall).
struct Screen {
  std::string name;  // "front", "left", "right", "floor"
  Vec3 lower_left{};
  Vec3 lower_right{};
  Vec3 upper_left{};
  int width_px = 1400;
  int height_px = 1050;
};

// Which screen and eye a replica renders.
struct ReplicaView {
  std::string screen;
  Eye eye = Eye::left;
};

struct Endpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
};

// Which tracking system the master reads (docs/dtrack.md): the DAVE's own ASCII
// request/reply over TCP (DESIGN.md §6), or ART DTrack's datagrams over UDP.
enum class TrackingProtocol { dave, dtrack };

// [tracking.dtrack.buttons]: Flystick button indices (0-based bits of its 6df2 button
// words) for IMC's joystick buttons; -1: none.
struct DtrackButtons {
  int trigger = 0;
  int pull_out = 1;
  int cursor_up = 2;
  int push_in = 3;
  int cursor_down = 4;
  int undo = -1;  // a press uses the undo / redo tool (docs/dtrack.md); -1: none
  int redo = -1;
};

// [tracking.dtrack]: where DTrack's datagrams arrive and how its room and devices map
// onto IMC's (protocol/dtrack_room.h DtrackMapping has the same fields).
struct DtrackConfig {
  Endpoint listen{"0.0.0.0", 5000};  // local address and UDP port DTrack sends to
  std::string multicast;             // a group DTrack sends to, joined; "": unicast
  std::string multicast_interface;   // IPv4 address of the joining interface; "": the OS's
  int frame_rate_hz = 60;            // DTrack's measurement rate, whole Hz (one counter step)
  std::uint32_t head_body = 0;       // 0..65535: the 6d body worn as the glasses
  std::uint32_t wand_flystick = 0;   // 0..255: the 6df2 Flystick used as the wand
  // room = rotation * (dtrack_mm / 1000) + translation_m; rows of the rotation.
  std::array<double, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 translation_m{0.0, 0.0, 0.0};
  DtrackButtons buttons;
  int cursor_axis = -1;  // a joystick axis as cursor up (> 0.5) / down (< -0.5); -1: none
};

// [input] the steady cursor (docs/controls.md): the One Euro filter on the tracked
// glasses and wand (master/pose_filter.h) and the cursor shown on the surface. Recorded
// in captures (version 4), so replays filter as the live session did.
struct InputConfig {
  bool filter = true;
  double min_cutoff_hz = 0.07;        // the cutoff at rest
  double beta_s_per_m = 15.0;         // cutoff increase per m/s of hand speed above the floor
  double d_cutoff_hz = 1.0;           // the speed estimate's low-pass
  double speed_floor_m_per_s = 0.12;  // speeds up to this are tremor
  bool surface_cursor = true;         // the cursor where the picking ray meets the surface
};

// [tools] selection: how a tool model is selected (thesis §2.3.3 touch, §5.1 look-and-point).
enum class ToolSelectionMode { touch, point };

struct Config {
  // [room]
  std::vector<Screen> screens;
  double eye_separation_m = 0.065;
  std::vector<ReplicaView> replicas;  // index = replica id (0..7)
  // [network]
  Endpoint master_listen{"127.0.0.1", 7000};
  Endpoint sync_udp{"127.0.0.1", 7001};  // a multicast group or the first unicast target
  std::vector<Endpoint> sync_unicast;    // extra unicast targets (empty: only sync_udp)
  int sync_interval_ms = 10;
  std::size_t replica_queue_limit_bytes = 64u << 20;
  std::string key_file;  // the session key (docs/network_lab.md); "": none, a warning at start
  // [tracking]
  TrackingProtocol tracking_protocol = TrackingProtocol::dave;
  Endpoint tracking{"127.0.0.1", 7700};
  int tracking_rate_hz = 50;
  DtrackConfig dtrack;  // [tracking.dtrack]
  // [modeller]
  double quality_edge_length_m = 0.04;  // preferred edge length L
  // Scene mode: a modeller or load tool starts a new object instead of replacing the
  // scene, and the object tools are on (docs/architecture.md §5 "Scene objects").
  bool scene_mode = true;
  // [undo] the undo history's bounds (the master sends them as SET_UNDO_LIMITS when they
  // are not the Scene's defaults; docs/architecture.md §5 "Undo and redo")
  std::uint32_t undo_max_edits = 256;
  std::uint32_t undo_memory_mb = 64;
  // [joystick] the real joystick's buttons (0-based, as GLFW counts them) that work the
  // undo and redo tools; -1 = none. The thesis' joystick has five (0..4).
  int joystick_undo_button = 5;
  int joystick_redo_button = 6;
  // [publish] the session log on NATS JetStream (docs/nats.md): nats://HOST:PORT[,...]
  // (empty: no publishing), the stream's replicas, seconds between keyframes
  std::string publish_nats;
  int publish_replicas = 1;
  double publish_keyframe_interval_s = 10.0;
  // [session] durable sessions (docs/architecture.md §5 "Durable sessions"): the
  // directory that holds one folder per master run (empty: $XDG_STATE_HOME/imc/sessions,
  // else ~/.local/state/imc/sessions), the write-ahead log's flush policy ("tick": every
  // tick's commands are written before they are sent and fdatasync'd right after;
  // "off": written in batches, never synced), keyframe cadence and the rotation.
  std::string session_dir;
  // [session] mesh_dir: the mesh library (empty: $XDG_DATA_HOME/imc/meshes, else
  // ~/.local/share/imc/meshes; master/net/mesh_library.h).
  std::string session_mesh_dir;
  std::string session_wal_flush = "tick";
  int session_wal_sync_interval_ms = 0;  // "tick": at most one fdatasync per this (0: each tick)
  double session_keyframe_interval_s = 5.0;
  std::uint32_t session_keyframe_commands = 300;
  std::uint32_t session_keep = 20;            // newest session folders kept (older: deleted)
  std::uint64_t session_max_total_mb = 2048;  // and the oldest deleted beyond this total
  // [joystick] the rest of the real joystick's mapping (master/gui/joystick.h
  // JoystickMapping; docs/controls.md §4): buttons 0-based, axes 0-based, -1 = none.
  int joystick_trigger_button = 0;
  int joystick_trigger_axis = -1;            // analog trigger: -1 released .. +1 full
  double joystick_trigger_dead_zone = 0.05;  // of the analog trigger's 0..1 travel
  int joystick_pull_out_button = 1;
  int joystick_cursor_up_button = 2;
  int joystick_push_in_button = 3;
  int joystick_cursor_down_button = 4;
  int joystick_cursor_axis = 1;  // below -threshold: cursor up, above: cursor down
  double joystick_axis_threshold = 0.5;
  // cursor_mode: "eye_line" (thesis Figure 2.12) or "rotation" (the wand's own
  // direction, Figure 2.13, §2.3.4); recorded in captures.
  bool joystick_cursor_rotation = false;
  InputConfig input;                                            // [input]
  ToolSelectionMode tool_selection = ToolSelectionMode::point;  // [tools] selection
  // [audio]
  bool audio_enabled = true;
  double audio_volume = 0.8;
  // [render] the switches for slow machines (thesis §3.3.2) and the window scale
  bool draw_environment = true;
  bool draw_shadows = true;
  bool use_shaders = true;
  bool shadow_mapping =
      false;  // with draw_shadows: a light depth map instead of the floor projection
  bool multi_texture = true;  // landscapes blend sand/grass/rock/snow from their vertex RGBA
  double window_scale =
      0.25;  // `scripts/launch full`: windows of this share of each screen's pixels

  const Screen* find_screen(const std::string& name) const;
};

// The configuration, or an error naming the file, the key (or the line and column of a
// TOML syntax error) and what was expected:
// "room.toml: modeller.quality_edge_length_m: expected a number".
base::Result<Config> load_file(const std::string& path);
base::Result<Config> load_string(const std::string& toml_text, const std::string& source_name);

// "host:port" -> Endpoint; nullopt when malformed.
std::optional<Endpoint> parse_endpoint(const std::string& text);
// "host:port", or "port" alone with `default_host`; nullopt when malformed.
std::optional<Endpoint> parse_port_or_endpoint(const std::string& text,
                                               const std::string& default_host);
// Whether `host` is a numeric multicast group: IPv4 224.0.0.0 to 239.255.255.255, or an
// IPv6 address in ff00::/8.
bool is_multicast_address(const std::string& host);

}  // namespace imc::config
