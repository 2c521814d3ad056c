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
  // [tracking]
  Endpoint tracking{"127.0.0.1", 7700};
  int tracking_rate_hz = 50;
  // [modeller]
  double quality_edge_length_m = 0.04;  // preferred edge length L
  // [undo] the undo history's bounds (the master sends them as SET_UNDO_LIMITS when they
  // are not the Scene's defaults; docs/architecture.md §5 "Undo and redo")
  std::uint32_t undo_max_edits = 256;
  std::uint32_t undo_memory_mb = 64;
  // [joystick] the real joystick's buttons (0-based, as GLFW counts them) that work the
  // undo and redo tools; -1 = none. The thesis' joystick has five (0..4).
  int joystick_undo_button = 5;
  int joystick_redo_button = 6;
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

}  // namespace imc::config
