// TOML -> Config. Every key is optional; a present key of the wrong type or range is
// an error naming the file, the key and what was expected.
#define TOML_EXCEPTIONS 0
#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string_view>

#include "config/config.h"

namespace imc::config {
namespace {

struct Reader {
  std::string source;
  std::optional<base::Error> error;

  template <typename T>
  void read(const toml::node_view<const toml::node>& node, const std::string& key, T& out) {
    if (error || !node) return;
    if constexpr (std::is_same_v<T, bool>) {
      // value<bool>() would also take an integer (1 -> true): only a TOML boolean counts.
      if (auto v = node.value_exact<bool>()) {
        out = *v;
        return;
      }
      fail(key, "a boolean");
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (auto v = node.value<std::string>()) {
        out = *v;
        return;
      }
      fail(key, "a string");
    } else if constexpr (std::is_floating_point_v<T>) {
      if (auto v = node.value<double>()) {
        out = static_cast<T>(*v);
        return;
      }
      fail(key, "a number");
    } else {
      if (auto v = node.value<std::int64_t>()) {
        if (*v >= 0 || std::is_signed_v<T>) {
          out = static_cast<T>(*v);
          return;
        }
      }
      fail(key, "a non-negative integer");
    }
  }

  void read_vec3(const toml::node_view<const toml::node>& node, const std::string& key, Vec3& out) {
    if (error || !node) return;
    const auto* array = node.as_array();
    if (!array || array->size() != 3) return fail(key, "an array of 3 numbers");
    for (std::size_t i = 0; i < 3; ++i) {
      auto v = (*array)[i].value<double>();
      if (!v) return fail(key, "an array of 3 numbers");
      out[i] = *v;
    }
  }

  void read_endpoint(const toml::node_view<const toml::node>& node, const std::string& key,
                     Endpoint& out) {
    if (error || !node) return;
    auto text = node.value<std::string>();
    auto parsed = text ? parse_endpoint(*text) : std::nullopt;
    if (!parsed) return fail(key, "\"host:port\"");
    out = *parsed;
  }

  void fail(const std::string& key, const std::string& expected, const std::string& got = "") {
    if (!error)
      error.emplace(base::ErrorKind::bad_value, source, base::Location{}, key, expected, got);
  }

  // An integer in [lo, hi]; `expected` names the range in the error.
  template <typename T>
  void read_int(const toml::node_view<const toml::node>& node, const std::string& key, T& out,
                std::int64_t lo, std::int64_t hi, const std::string& expected) {
    if (error || !node) return;
    const auto v = node.value_exact<std::int64_t>();
    if (!v || *v < lo || *v > hi) return fail(key, expected);
    out = static_cast<T>(*v);
  }

  // Every key of the table at `node` is one of `known`.
  void known_keys(const toml::node_view<const toml::node>& node, const std::string& prefix,
                  std::initializer_list<std::string_view> known) {
    if (error || !node) return;
    const auto* table = node.as_table();
    if (!table) return fail(prefix, "a table");
    for (const auto& [key, value] : *table) {
      (void)value;
      if (std::find(known.begin(), known.end(), key.str()) != known.end()) continue;
      std::string list;
      for (const auto k : known) list.append(list.empty() ? "" : ", ").append(k);
      return fail(prefix + "." + std::string(key.str()), "one of " + list);
    }
  }
};

// Whether a row-major matrix is a rotation (rows orthonormal, determinant +1) within
// `tolerance` (protocol/dtrack_room.h checks DTrack's matrices the same way).
bool is_rotation(const std::array<double, 9>& r, double tolerance) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double dot =
          r[i * 3] * r[j * 3] + r[i * 3 + 1] * r[j * 3 + 1] + r[i * 3 + 2] * r[j * 3 + 2];
      if (!(std::fabs(dot - (i == j ? 1.0 : 0.0)) <= tolerance)) return false;
    }
  }
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  return std::fabs(det - 1.0) <= tolerance;
}

// "a.b.c.d" with each part 0..255; the first part returned in `first`.
bool is_ipv4(const std::string& text, int* first = nullptr) {
  int parts = 0;
  std::size_t at = 0;
  while (parts < 4) {
    unsigned v = 0;
    const char* begin = text.data() + at;
    const auto [ptr, ec] = std::from_chars(begin, text.data() + text.size(), v);
    if (ec != std::errc{} || ptr == begin || ptr - begin > 3 || v > 255) return false;
    if (parts == 0 && first) *first = static_cast<int>(v);
    at = static_cast<std::size_t>(ptr - text.data());
    if (++parts < 4) {
      if (at >= text.size() || text[at] != '.') return false;
      ++at;
    }
  }
  return at == text.size();
}

void read_dtrack(const toml::node_view<const toml::node>& top, Config& c, Reader& r) {
  const auto tracking = top["tracking"];
  if (auto protocol = tracking["protocol"]; protocol && !r.error) {
    const auto text = protocol.value_exact<std::string>();
    if (text && *text == "dave") {
      c.tracking_protocol = TrackingProtocol::dave;
    } else if (text && *text == "dtrack") {
      c.tracking_protocol = TrackingProtocol::dtrack;
    } else {
      r.fail("tracking.protocol", "\"dave\" or \"dtrack\"",
             text ? "\"" + *text + "\"" : std::string("a value that is not a string"));
    }
  }
  const auto d = tracking["dtrack"];
  if (!d) return;
  DtrackConfig& t = c.dtrack;
  r.known_keys(d, "tracking.dtrack",
               {"listen", "multicast", "multicast_interface", "frame_rate_hz", "head_body",
                "wand_flystick", "rotation", "translation_m", "buttons", "cursor_axis"});
  r.read_endpoint(d["listen"], "tracking.dtrack.listen", t.listen);
  r.read(d["multicast"], "tracking.dtrack.multicast", t.multicast);
  if (!r.error && !t.multicast.empty() && !is_multicast_address(t.multicast)) {
    r.fail("tracking.dtrack.multicast",
           "a multicast group (224.0.0.0 to 239.255.255.255, ff00::/8) or \"\"",
           "\"" + t.multicast + "\"");
  }
  r.read(d["multicast_interface"], "tracking.dtrack.multicast_interface", t.multicast_interface);
  if (!r.error && !t.multicast_interface.empty() && !is_ipv4(t.multicast_interface)) {
    r.fail("tracking.dtrack.multicast_interface", "an IPv4 address or \"\"",
           "\"" + t.multicast_interface + "\"");
  }
  r.read_int(d["frame_rate_hz"], "tracking.dtrack.frame_rate_hz", t.frame_rate_hz, 1, 1000,
             "a whole rate 1..1000 (Hz)");
  r.read_int(d["head_body"], "tracking.dtrack.head_body", t.head_body, 0, 65535,
             "a body id 0..65535");
  r.read_int(d["wand_flystick"], "tracking.dtrack.wand_flystick", t.wand_flystick, 0, 255,
             "a Flystick id 0..255");
  if (auto rot = d["rotation"]; rot && !r.error) {
    const auto* rows = rot.as_array();
    bool ok = rows && rows->size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) {
      const auto* row = (*rows)[i].as_array();
      ok = row && row->size() == 3;
      for (std::size_t j = 0; ok && j < 3; ++j) {
        const auto v = (*row)[j].value<double>();
        ok = v.has_value();
        if (ok) t.rotation[i * 3 + j] = *v;
      }
    }
    if (!ok) {
      r.fail("tracking.dtrack.rotation", "3 rows of 3 numbers");
    } else if (!is_rotation(t.rotation, 1e-6)) {
      r.fail("tracking.dtrack.rotation",
             "a rotation (orthonormal rows, determinant +1, within 1e-6)");
    }
  }
  r.read_vec3(d["translation_m"], "tracking.dtrack.translation_m", t.translation_m);
  const auto b = d["buttons"];
  r.known_keys(b, "tracking.dtrack.buttons",
               {"trigger", "pull_out", "cursor_up", "push_in", "cursor_down", "undo", "redo"});
  const std::string button = "a button index 0..255 or -1 (none)";
  r.read_int(b["trigger"], "tracking.dtrack.buttons.trigger", t.buttons.trigger, -1, 255, button);
  r.read_int(b["pull_out"], "tracking.dtrack.buttons.pull_out", t.buttons.pull_out, -1, 255,
             button);
  r.read_int(b["cursor_up"], "tracking.dtrack.buttons.cursor_up", t.buttons.cursor_up, -1, 255,
             button);
  r.read_int(b["push_in"], "tracking.dtrack.buttons.push_in", t.buttons.push_in, -1, 255, button);
  r.read_int(b["cursor_down"], "tracking.dtrack.buttons.cursor_down", t.buttons.cursor_down, -1,
             255, button);
  r.read_int(b["undo"], "tracking.dtrack.buttons.undo", t.buttons.undo, -1, 255, button);
  r.read_int(b["redo"], "tracking.dtrack.buttons.redo", t.buttons.redo, -1, 255, button);
  r.read_int(d["cursor_axis"], "tracking.dtrack.cursor_axis", t.cursor_axis, -1, 31,
             "an axis index 0..31 or -1 (none)");
}

void read_input(const toml::node_view<const toml::node>& top, Config& c, Reader& r) {
  const auto in = top["input"];
  r.known_keys(in, "input",
               {"filter", "min_cutoff_hz", "beta_s_per_m", "d_cutoff_hz", "speed_floor_m_per_s",
                "surface_cursor"});
  InputConfig& i = c.input;
  r.read(in["filter"], "input.filter", i.filter);
  r.read(in["min_cutoff_hz"], "input.min_cutoff_hz", i.min_cutoff_hz);
  r.read(in["beta_s_per_m"], "input.beta_s_per_m", i.beta_s_per_m);
  r.read(in["d_cutoff_hz"], "input.d_cutoff_hz", i.d_cutoff_hz);
  r.read(in["speed_floor_m_per_s"], "input.speed_floor_m_per_s", i.speed_floor_m_per_s);
  r.read(in["surface_cursor"], "input.surface_cursor", i.surface_cursor);
  if (r.error) return;
  if (!(i.min_cutoff_hz > 0.0 && i.min_cutoff_hz <= 100.0))
    r.fail("input.min_cutoff_hz", "a frequency in (0, 100] Hz");
  else if (!(i.beta_s_per_m >= 0.0 && i.beta_s_per_m <= 1000.0))
    r.fail("input.beta_s_per_m", "0..1000 s/m");
  else if (!(i.d_cutoff_hz > 0.0 && i.d_cutoff_hz <= 100.0))
    r.fail("input.d_cutoff_hz", "a frequency in (0, 100] Hz");
  else if (!(i.speed_floor_m_per_s >= 0.0 && i.speed_floor_m_per_s <= 10.0))
    r.fail("input.speed_floor_m_per_s", "0..10 m/s");
}

void read_joystick(const toml::node_view<const toml::node>& top, Config& c, Reader& r) {
  const auto j = top["joystick"];
  r.known_keys(j, "joystick",
               {"undo_button", "redo_button", "trigger_button", "trigger_axis", "trigger_dead_zone",
                "pull_out_button", "cursor_up_button", "push_in_button", "cursor_down_button",
                "cursor_axis", "axis_threshold", "cursor_mode"});
  const std::pair<const char*, int*> buttons[] = {
      {"undo_button", &c.joystick_undo_button},
      {"redo_button", &c.joystick_redo_button},
      {"trigger_button", &c.joystick_trigger_button},
      {"pull_out_button", &c.joystick_pull_out_button},
      {"cursor_up_button", &c.joystick_cursor_up_button},
      {"push_in_button", &c.joystick_push_in_button},
      {"cursor_down_button", &c.joystick_cursor_down_button}};
  for (const auto& [key, out] : buttons)
    r.read_int(j[key], std::string("joystick.") + key, *out, -1, 63,
               "a button 0..63, or -1 for none");
  r.read_int(j["trigger_axis"], "joystick.trigger_axis", c.joystick_trigger_axis, -1, 15,
             "an axis 0..15, or -1 for none");
  r.read_int(j["cursor_axis"], "joystick.cursor_axis", c.joystick_cursor_axis, -1, 15,
             "an axis 0..15, or -1 for none");
  r.read(j["trigger_dead_zone"], "joystick.trigger_dead_zone", c.joystick_trigger_dead_zone);
  r.read(j["axis_threshold"], "joystick.axis_threshold", c.joystick_axis_threshold);
  std::string mode;
  r.read(j["cursor_mode"], "joystick.cursor_mode", mode);
  if (r.error) return;
  if (!(c.joystick_trigger_dead_zone >= 0.0 && c.joystick_trigger_dead_zone < 1.0))
    return r.fail("joystick.trigger_dead_zone", "a share of the travel in [0, 1)");
  if (!(c.joystick_axis_threshold > 0.0 && c.joystick_axis_threshold < 1.0))
    return r.fail("joystick.axis_threshold", "an axis value in (0, 1)");
  if (mode == "rotation")
    c.joystick_cursor_rotation = true;
  else if (mode == "eye_line")
    c.joystick_cursor_rotation = false;
  else if (!mode.empty())
    r.fail("joystick.cursor_mode", "\"eye_line\" or \"rotation\"", "\"" + mode + "\"");
}

void read_tools(const toml::node_view<const toml::node>& top, Config& c, Reader& r) {
  const auto tools = top["tools"];
  r.known_keys(tools, "tools", {"selection"});
  std::string selection;
  r.read(tools["selection"], "tools.selection", selection);
  if (r.error || selection.empty()) return;
  if (selection == "point")
    c.tool_selection = ToolSelectionMode::point;
  else if (selection == "touch")
    c.tool_selection = ToolSelectionMode::touch;
  else
    r.fail("tools.selection", "\"point\" or \"touch\"", "\"" + selection + "\"");
}

// [publish] and [session]: the read values; check_session judges [session]'s once the
// whole file was read.
void read_publish_and_session(const toml::node_view<const toml::node>& top, Config& c, Reader& r) {
  r.read(top["publish"]["nats"], "publish.nats", c.publish_nats);
  r.read(top["publish"]["replicas"], "publish.replicas", c.publish_replicas);
  r.read(top["publish"]["keyframe_interval_s"], "publish.keyframe_interval_s",
         c.publish_keyframe_interval_s);
  r.read(top["session"]["dir"], "session.dir", c.session_dir);
  r.read(top["session"]["mesh_dir"], "session.mesh_dir", c.session_mesh_dir);
  r.read(top["session"]["wal_flush"], "session.wal_flush", c.session_wal_flush);
  r.read(top["session"]["wal_sync_interval_ms"], "session.wal_sync_interval_ms",
         c.session_wal_sync_interval_ms);
  r.read(top["session"]["keyframe_interval_s"], "session.keyframe_interval_s",
         c.session_keyframe_interval_s);
  r.read(top["session"]["keyframe_commands"], "session.keyframe_commands",
         c.session_keyframe_commands);
  r.read(top["session"]["keep"], "session.keep", c.session_keep);
  r.read(top["session"]["max_total_mb"], "session.max_total_mb", c.session_max_total_mb);
}

void check_session(const Config& c, Reader& r) {
  if (c.session_wal_flush != "tick" && c.session_wal_flush != "off")
    r.fail("session.wal_flush", "\"tick\" or \"off\"", c.session_wal_flush);
  else if (!(c.session_keyframe_interval_s > 0.0 && c.session_keyframe_interval_s <= 3600.0))
    r.fail("session.keyframe_interval_s", "seconds in (0, 3600]");
  else if (c.session_keyframe_commands < 1)
    r.fail("session.keyframe_commands", "1 or more commands");
  else if (c.session_wal_sync_interval_ms < 0 || c.session_wal_sync_interval_ms > 60000)
    r.fail("session.wal_sync_interval_ms", "0..60000 ms");
  else if (c.session_keep < 1)
    r.fail("session.keep", "1 or more sessions");
}

Config parse(const toml::table& root, Reader& r) {
  Config c;
  const toml::node_view<const toml::node> top{root};
  r.read(top["room"]["eye_separation_m"], "room.eye_separation_m", c.eye_separation_m);
  if (const auto* screens = top["room"]["screens"].as_array()) {
    for (std::size_t i = 0; i < screens->size(); ++i) {
      const std::string prefix = "room.screens[" + std::to_string(i) + "]";
      const auto* t = (*screens)[i].as_table();
      if (!t) {
        r.fail(prefix, "a table");
        break;
      }
      const toml::node_view<const toml::node> s{*t};
      Screen screen;
      r.read(s["name"], prefix + ".name", screen.name);
      r.read_vec3(s["lower_left"], prefix + ".lower_left", screen.lower_left);
      r.read_vec3(s["lower_right"], prefix + ".lower_right", screen.lower_right);
      r.read_vec3(s["upper_left"], prefix + ".upper_left", screen.upper_left);
      r.read(s["width_px"], prefix + ".width_px", screen.width_px);
      r.read(s["height_px"], prefix + ".height_px", screen.height_px);
      if (screen.name.empty()) r.fail(prefix + ".name", "a non-empty string");
      c.screens.push_back(screen);
    }
  }
  if (const auto* replicas = top["room"]["replicas"].as_array()) {
    for (std::size_t i = 0; i < replicas->size(); ++i) {
      const std::string prefix = "room.replicas[" + std::to_string(i) + "]";
      auto text = (*replicas)[i].value<std::string>();  // "front:left"
      const auto colon = text ? text->find(':') : std::string::npos;
      if (colon == std::string::npos) {
        r.fail(prefix, "\"SCREEN:left\" or \"SCREEN:right\"");
        break;
      }
      ReplicaView view{text->substr(0, colon), Eye::left};
      const std::string eye = text->substr(colon + 1);
      if (eye == "right")
        view.eye = Eye::right;
      else if (eye != "left") {
        r.fail(prefix, "\"SCREEN:left\" or \"SCREEN:right\"");
        break;
      }
      if (!c.find_screen(view.screen)) {
        r.fail(prefix, "the name of a screen in room.screens");
        break;
      }
      c.replicas.push_back(view);
    }
  }
  r.read_endpoint(top["network"]["master_listen"], "network.master_listen", c.master_listen);
  r.read_endpoint(top["network"]["sync_udp"], "network.sync_udp", c.sync_udp);
  if (const auto* extra = top["network"]["sync_unicast"].as_array()) {
    for (std::size_t i = 0; i < extra->size(); ++i) {
      Endpoint e;
      r.read_endpoint(toml::node_view<const toml::node>{(*extra)[i]},
                      "network.sync_unicast[" + std::to_string(i) + "]", e);
      c.sync_unicast.push_back(e);
    }
  }
  r.read(top["network"]["sync_interval_ms"], "network.sync_interval_ms", c.sync_interval_ms);
  r.read(top["network"]["replica_queue_limit_bytes"], "network.replica_queue_limit_bytes",
         c.replica_queue_limit_bytes);
  r.read(top["network"]["key_file"], "network.key_file", c.key_file);
  r.read_endpoint(top["tracking"]["server"], "tracking.server", c.tracking);
  r.read(top["tracking"]["rate_hz"], "tracking.rate_hz", c.tracking_rate_hz);
  read_dtrack(top, c, r);
  r.read(top["modeller"]["quality_edge_length_m"], "modeller.quality_edge_length_m",
         c.quality_edge_length_m);
  r.read(top["modeller"]["scene_mode"], "modeller.scene_mode", c.scene_mode);
  r.read(top["undo"]["max_edits"], "undo.max_edits", c.undo_max_edits);
  r.read(top["undo"]["memory_mb"], "undo.memory_mb", c.undo_memory_mb);
  read_joystick(top, c, r);
  read_input(top, c, r);
  read_tools(top, c, r);
  read_publish_and_session(top, c, r);
  r.read(top["audio"]["enabled"], "audio.enabled", c.audio_enabled);
  r.read(top["audio"]["volume"], "audio.volume", c.audio_volume);
  r.read(top["render"]["draw_environment"], "render.draw_environment", c.draw_environment);
  r.read(top["render"]["draw_shadows"], "render.draw_shadows", c.draw_shadows);
  r.read(top["render"]["use_shaders"], "render.use_shaders", c.use_shaders);
  r.read(top["render"]["shadow_mapping"], "render.shadow_mapping", c.shadow_mapping);
  r.read(top["render"]["multi_texture"], "render.multi_texture", c.multi_texture);
  r.read(top["render"]["window_scale"], "render.window_scale", c.window_scale);

  if (!r.error) {
    if (!(c.quality_edge_length_m > 0.001 && c.quality_edge_length_m < 10.0))
      r.fail("modeller.quality_edge_length_m", "a length in (0.001, 10) metres");
    else if (c.publish_replicas < 1 || c.publish_replicas > 5)
      r.fail("publish.replicas", "1..5");
    else if (!(c.publish_keyframe_interval_s >= 0.1 && c.publish_keyframe_interval_s <= 3600.0))
      r.fail("publish.keyframe_interval_s", "0.1..3600 seconds");
    else if (c.sync_interval_ms <= 0 || c.sync_interval_ms > 1000)
      r.fail("network.sync_interval_ms", "1..1000");
    else if (c.tracking_rate_hz <= 0 || c.tracking_rate_hz > 1000)
      r.fail("tracking.rate_hz", "1..1000");
    else if (!(c.window_scale > 0.0 && c.window_scale <= 1.0))
      r.fail("render.window_scale", "a scale in (0, 1]");
    else if (c.undo_max_edits < 1 || c.undo_max_edits > (1u << 20))
      r.fail("undo.max_edits", "1..1048576 edits");
    else if (c.undo_memory_mb < 1 || c.undo_memory_mb > (1u << 20))
      r.fail("undo.memory_mb", "1..1048576 MiB");
    else
      check_session(c, r);
  }
  return c;
}

}  // namespace

const Screen* Config::find_screen(const std::string& name) const {
  for (const auto& s : screens)
    if (s.name == name) return &s;
  return nullptr;
}

std::optional<Endpoint> parse_endpoint(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) return std::nullopt;
  unsigned port = 0;
  const char* first = text.data() + colon + 1;
  const char* last = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(first, last, port);
  if (ec != std::errc{} || ptr != last || port > 65535) return std::nullopt;
  return Endpoint{text.substr(0, colon), static_cast<std::uint16_t>(port)};
}

std::optional<Endpoint> parse_port_or_endpoint(const std::string& text,
                                               const std::string& default_host) {
  if (text.find(':') != std::string::npos) return parse_endpoint(text);
  return parse_endpoint(default_host + ":" + text);
}

bool is_multicast_address(const std::string& text) {
  int first = 0;
  if (is_ipv4(text, &first)) return first >= 224 && first <= 239;
  return text.size() > 2 && (text[0] == 'f' || text[0] == 'F') &&
         (text[1] == 'f' || text[1] == 'F') && text.find(':') != std::string::npos;
}

namespace {

// A byte outside ASCII where TOML allows none: outside comments and strings. toml++ 3.3
// (Debian 12) reaches __builtin_unreachable() in is_non_ascii_horizontal_whitespace for
// most such characters (found by tests/fuzz/config_fuzz.cpp), so they are refused here,
// before it sees them. TOML 1.0 allows none there either (bare keys are ASCII).
std::optional<base::Error> non_ascii_outside_strings(std::string_view t,
                                                     const std::string& source_name) {
  std::uint32_t line = 1, column = 0;
  std::string_view quote;  // the open string's delimiter: " ' """ '''
  bool comment = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      comment = false;
      if (quote.size() == 1) quote = {};  // a one-line string ends at the line (an error)
      continue;
    }
    if (comment) continue;
    if (!quote.empty()) {
      if (c == '\\' && quote[0] == '"') {
        ++i;  // an escape: the next byte belongs to the string
        ++column;
      } else if (t.substr(i, quote.size()) == quote) {
        i += quote.size() - 1;
        quote = {};
      }
      continue;
    }
    if (c == '#') {
      comment = true;
    } else if (c == '"' || c == '\'') {
      const std::string_view triple = c == '"' ? std::string_view(R"(""")") : "'''";
      quote = t.substr(i, 3) == triple ? triple : t.substr(i, 1);
      i += quote.size() - 1;
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      return base::Error{base::ErrorKind::syntax, source_name, base::at_line(line, column),
                         "a non-ASCII character outside a string or comment"};
    }
  }
  return std::nullopt;
}

}  // namespace

base::Result<Config> load_string(const std::string& toml_text, const std::string& source_name) {
  if (auto bad = non_ascii_outside_strings(toml_text, source_name)) return std::move(*bad);
  toml::parse_result parsed = toml::parse(toml_text, source_name);
  if (!parsed) {
    const auto& err = parsed.error();
    return base::Error{base::ErrorKind::syntax, source_name,
                       base::at_line(err.source().begin.line, err.source().begin.column),
                       std::string(err.description())};
  }
  Reader reader{source_name, std::nullopt};
  Config c = parse(parsed.table(), reader);
  if (reader.error) return std::move(*reader.error);
  return c;
}

base::Result<Config> load_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return base::Error{base::ErrorKind::io, path, {}, "cannot open file"};
  std::ostringstream text;
  text << in.rdbuf();
  return load_string(text.str(), path);
}

}  // namespace imc::config
