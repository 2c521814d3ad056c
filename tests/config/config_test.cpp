#include <doctest/doctest.h>

#include "config/config.h"

using namespace imc::config;

TEST_CASE("the bundled default config describes the DAVE") {
  auto loaded = load_file(IMC_SOURCE_DIR "/config/default.toml");
  REQUIRE_MESSAGE(loaded.ok(), loaded.error());
  const Config& c = loaded.value();
  CHECK(c.screens.size() == 4);
  CHECK(c.replicas.size() == 8);
  REQUIRE(c.find_screen("front") != nullptr);
  CHECK(c.find_screen("front")->lower_left[2] == doctest::Approx(-1.65));
  CHECK(c.master_listen.port == 7000);
  CHECK(c.tracking_rate_hz == 50);
  CHECK(c.sync_interval_ms == 10);
}

TEST_CASE("a key of the wrong type is named with what was expected") {
  auto loaded = load_string("[modeller]\nquality_edge_length_m = \"big\"\n", "room.toml");
  CHECK_FALSE(loaded.ok());
  CHECK(loaded.error().message() == "room.toml: modeller.quality_edge_length_m: expected a number");
}

TEST_CASE("an out-of-range quality parameter is refused") {
  auto loaded = load_string("[modeller]\nquality_edge_length_m = 0.0\n", "room.toml");
  CHECK(loaded.error().message() ==
        "room.toml: modeller.quality_edge_length_m: expected a length in (0.001, 10) metres");
}

TEST_CASE("a replica naming an unknown screen is refused") {
  auto loaded = load_string("[room]\nreplicas = [\"ceiling:left\"]\n", "room.toml");
  CHECK(loaded.error().message() ==
        "room.toml: room.replicas[0]: expected the name of a screen in room.screens");
}

TEST_CASE("TOML syntax errors carry line and column") {
  auto loaded = load_string("[room\n", "bad.toml");
  CHECK_FALSE(loaded.ok());
  CHECK(loaded.error().message().rfind("bad.toml:1:", 0) == 0);
}

TEST_CASE("a non-ASCII character outside strings and comments is refused before toml++ sees it") {
  // toml++ 3.3 reaches __builtin_unreachable() on most of these (tests/fuzz/config_fuzz.cpp).
  auto bare = load_string("[modeller]\nquality_edge_length_m = 0.04\xC2\xA1\n", "room.toml");
  REQUIRE_FALSE(bare.ok());
  CHECK(bare.error().message() ==
        "room.toml:2:29: a non-ASCII character outside a string or comment");
  // In comments and every kind of string they are text like any other.
  auto fine = load_string(
      "# \xC2\xA7 5.1\n[session]\nname = \"caf\xC3\xA9 \\\" \xC2\xA1\"\n"
      "[tracking]\nserver = '127.0.0.1:7000' # \xC2\xA1\n"
      "[network]\nkey_file = \"\"\"\xC2\xA1\"\"\"\n",
      "room.toml");
  CHECK_MESSAGE(fine.ok(), fine.error().message());
}

TEST_CASE("endpoints parse host:port and refuse garbage") {
  CHECK(parse_endpoint("127.0.0.1:7000")->port == 7000);
  CHECK(parse_endpoint("localhost:65535")->host == "localhost");
  CHECK_FALSE(parse_endpoint("localhost"));
  CHECK_FALSE(parse_endpoint("host:70000"));
  CHECK_FALSE(parse_endpoint(":80"));
  CHECK_FALSE(parse_endpoint("host:8x"));
}

TEST_CASE("the [render] section: defaults, the bundled file, switches and errors naming file:key") {
  const Config defaults = load_string("", "empty.toml").value();
  CHECK(defaults.draw_environment);
  CHECK(defaults.draw_shadows);
  CHECK(defaults.use_shaders);
  CHECK_FALSE(defaults.shadow_mapping);
  CHECK(defaults.multi_texture);
  CHECK(defaults.window_scale == doctest::Approx(0.25));

  auto bundled = load_file(IMC_SOURCE_DIR "/config/default.toml");
  REQUIRE_MESSAGE(bundled.ok(), bundled.error());
  CHECK(bundled->draw_environment);
  CHECK(bundled->window_scale == doctest::Approx(0.25));

  auto slow = load_string(
      "[render]\ndraw_environment = false\ndraw_shadows = false\nuse_shaders = false\n"
      "shadow_mapping = true\nmulti_texture = false\nwindow_scale = 0.5\n",
      "slow.toml");
  REQUIRE_MESSAGE(slow.ok(), slow.error());
  CHECK_FALSE(slow->draw_environment);
  CHECK_FALSE(slow->draw_shadows);
  CHECK_FALSE(slow->use_shaders);
  CHECK(slow->shadow_mapping);
  CHECK_FALSE(slow->multi_texture);
  CHECK(slow->window_scale == doctest::Approx(0.5));

  CHECK(load_string("[render]\nuse_shaders = 1\n", "room.toml").error().message() ==
        "room.toml: render.use_shaders: expected a boolean");
  CHECK(load_string("[render]\nwindow_scale = \"half\"\n", "room.toml").error().message() ==
        "room.toml: render.window_scale: expected a number");
  CHECK(load_string("[render]\nwindow_scale = 0.0\n", "room.toml").error().message() ==
        "room.toml: render.window_scale: expected a scale in (0, 1]");
  CHECK(load_string("[render]\nwindow_scale = 1.5\n", "room.toml").error().message() ==
        "room.toml: render.window_scale: expected a scale in (0, 1]");
}

TEST_CASE("the [undo] and [joystick] sections: defaults, the bundled file, values and errors") {
  const Config defaults;
  CHECK(defaults.undo_max_edits == 256);
  CHECK(defaults.undo_memory_mb == 64);
  CHECK(defaults.joystick_undo_button == 5);
  CHECK(defaults.joystick_redo_button == 6);
  auto bundled = load_file(IMC_SOURCE_DIR "/config/default.toml");
  REQUIRE(bundled.ok());
  CHECK(bundled->undo_max_edits == 256);
  CHECK(bundled->undo_memory_mb == 64);
  CHECK(bundled->joystick_undo_button == 5);
  auto set = load_string(
      "[undo]\nmax_edits = 500\nmemory_mb = 256\n[joystick]\nundo_button = -1\nredo_button = 9\n",
      "room.toml");
  REQUIRE(set.ok());
  CHECK(set->undo_max_edits == 500);
  CHECK(set->undo_memory_mb == 256);
  CHECK(set->joystick_undo_button == -1);
  CHECK(set->joystick_redo_button == 9);
  CHECK(load_string("[undo]\nmax_edits = 0\n", "room.toml").error().message() ==
        "room.toml: undo.max_edits: expected 1..1048576 edits");
  CHECK(load_string("[undo]\nmemory_mb = -3\n", "room.toml").error().message() ==
        "room.toml: undo.memory_mb: expected a non-negative integer");
  CHECK(load_string("[joystick]\nredo_button = 64\n", "room.toml").error().message() ==
        "room.toml: joystick.redo_button: expected a button 0..63, or -1 for none");
}

TEST_CASE("the [publish] section (the session log on NATS): defaults, values and errors") {
  const Config defaults;
  CHECK(defaults.publish_nats.empty());
  CHECK(defaults.publish_replicas == 1);
  CHECK(defaults.publish_keyframe_interval_s == 10.0);
  auto bundled = load_file(IMC_SOURCE_DIR "/config/default.toml");
  REQUIRE(bundled.ok());
  CHECK(bundled->publish_nats.empty());  // no publishing unless asked
  CHECK(bundled->publish_keyframe_interval_s == 10.0);
  auto set = load_string(
      "[publish]\nnats = \"nats://10.0.0.5:4222/cave2\"\nreplicas = 3\nkeyframe_interval_s = 2.5\n",
      "room.toml");
  REQUIRE(set.ok());
  CHECK(set->publish_nats == "nats://10.0.0.5:4222/cave2");
  CHECK(set->publish_replicas == 3);
  CHECK(set->publish_keyframe_interval_s == 2.5);
  CHECK(load_string("[publish]\nreplicas = 0\n", "room.toml").error().message() ==
        "room.toml: publish.replicas: expected 1..5");
  CHECK(load_string("[publish]\nkeyframe_interval_s = 0.01\n", "room.toml").error().message() ==
        "room.toml: publish.keyframe_interval_s: expected 0.1..3600 seconds");
  CHECK(load_string("[publish]\nnats = 4222\n", "room.toml").error().message() ==
        "room.toml: publish.nats: expected a string");
}

TEST_CASE("[tracking] protocol and [tracking.dtrack]: defaults, a full table, exact errors") {
  const Config defaults = load_string("", "empty.toml").value();
  CHECK(defaults.tracking_protocol == TrackingProtocol::dave);
  CHECK(defaults.dtrack.listen.host == "0.0.0.0");
  CHECK(defaults.dtrack.listen.port == 5000);
  CHECK(defaults.dtrack.multicast.empty());
  CHECK(defaults.dtrack.frame_rate_hz == 60);
  CHECK(defaults.dtrack.head_body == 0);
  CHECK(defaults.dtrack.wand_flystick == 0);
  CHECK(defaults.dtrack.rotation == std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1});
  CHECK(defaults.dtrack.buttons.trigger == 0);
  CHECK(defaults.dtrack.buttons.cursor_down == 4);
  CHECK(defaults.dtrack.cursor_axis == -1);

  auto full = load_string(
      "[tracking]\nprotocol = \"dtrack\"\n"
      "[tracking.dtrack]\nlisten = \"192.168.0.10:5001\"\nmulticast = \"239.0.0.1\"\n"
      "multicast_interface = \"192.168.0.10\"\nframe_rate_hz = 100\nhead_body = 3\n"
      "wand_flystick = 1\nrotation = [[1, 0, 0], [0, 0, 1], [0, -1, 0]]\n"
      "translation_m = [0.0, -0.05, 1.65]\ncursor_axis = 1\n"
      "[tracking.dtrack.buttons]\ntrigger = 0\npull_out = 4\ncursor_up = -1\npush_in = 2\n"
      "cursor_down = -1\nundo = 5\nredo = 6\n",
      "cave.toml");
  REQUIRE_MESSAGE(full.ok(), full.error());
  const DtrackConfig& d = full->dtrack;
  CHECK(full->tracking_protocol == TrackingProtocol::dtrack);
  CHECK(d.listen.host == "192.168.0.10");
  CHECK(d.listen.port == 5001);
  CHECK(d.multicast == "239.0.0.1");
  CHECK(d.multicast_interface == "192.168.0.10");
  CHECK(d.frame_rate_hz == 100);
  CHECK(d.head_body == 3);
  CHECK(d.wand_flystick == 1);
  CHECK(d.rotation == std::array<double, 9>{1, 0, 0, 0, 0, 1, 0, -1, 0});
  CHECK(d.translation_m == Vec3{0.0, -0.05, 1.65});
  CHECK(d.cursor_axis == 1);
  CHECK(d.buttons.pull_out == 4);
  CHECK(d.buttons.cursor_up == -1);
  CHECK(d.buttons.push_in == 2);
  CHECK(d.buttons.undo == 5);
  CHECK(d.buttons.redo == 6);

  auto error = [](const std::string& toml) {
    auto r = load_string(toml, "room.toml");
    REQUIRE_FALSE(r.ok());
    return r.error().message();
  };
  CHECK(error("[tracking]\nprotocol = \"vrpn\"\n") ==
        "room.toml: tracking.protocol: expected \"dave\" or \"dtrack\", got \"vrpn\"");
  CHECK(error("[tracking]\nprotocol = 2\n") ==
        "room.toml: tracking.protocol: expected \"dave\" or \"dtrack\", got a value that is not a "
        "string");
  CHECK(error("[tracking.dtrack]\nlisten = \"5000\"\n") ==
        "room.toml: tracking.dtrack.listen: expected \"host:port\"");
  CHECK(error("[tracking.dtrack]\nmulticast = \"10.0.0.1\"\n") ==
        "room.toml: tracking.dtrack.multicast: expected a multicast group (224.0.0.0 to "
        "239.255.255.255, ff00::/8) or \"\", got \"10.0.0.1\"");
  CHECK(error("[tracking.dtrack]\nmulticast_interface = \"eth0\"\n") ==
        "room.toml: tracking.dtrack.multicast_interface: expected an IPv4 address or \"\", got "
        "\"eth0\"");
  CHECK(error("[tracking.dtrack]\nframe_rate_hz = 0\n") ==
        "room.toml: tracking.dtrack.frame_rate_hz: expected a whole rate 1..1000 (Hz)");
  CHECK(error("[tracking.dtrack]\nframe_rate_hz = 59.94\n") ==
        "room.toml: tracking.dtrack.frame_rate_hz: expected a whole rate 1..1000 (Hz)");
  CHECK(error("[tracking.dtrack]\nhead_body = -1\n") ==
        "room.toml: tracking.dtrack.head_body: expected a body id 0..65535");
  CHECK(error("[tracking.dtrack]\nhead_body = 1.5\n") ==
        "room.toml: tracking.dtrack.head_body: expected a body id 0..65535");
  CHECK(error("[tracking.dtrack]\nwand_flystick = 256\n") ==
        "room.toml: tracking.dtrack.wand_flystick: expected a Flystick id 0..255");
  CHECK(error("[tracking.dtrack]\nrotation = [1, 0, 0]\n") ==
        "room.toml: tracking.dtrack.rotation: expected 3 rows of 3 numbers");
  CHECK(error("[tracking.dtrack]\nrotation = [[1, 0, 0], [0, 1, 0], [0, 0, -1]]\n") ==
        "room.toml: tracking.dtrack.rotation: expected a rotation (orthonormal rows, determinant "
        "+1, within 1e-6)");
  CHECK(error("[tracking.dtrack]\nrotation = [[2, 0, 0], [0, 1, 0], [0, 0, 1]]\n") ==
        "room.toml: tracking.dtrack.rotation: expected a rotation (orthonormal rows, determinant "
        "+1, within 1e-6)");
  CHECK(error("[tracking.dtrack]\ntranslation_m = [0, 1]\n") ==
        "room.toml: tracking.dtrack.translation_m: expected an array of 3 numbers");
  CHECK(error("[tracking.dtrack.buttons]\ntrigger = 256\n") ==
        "room.toml: tracking.dtrack.buttons.trigger: expected a button index 0..255 or -1 (none)");
  CHECK(error("[tracking.dtrack.buttons]\nundo = 256\n") ==
        "room.toml: tracking.dtrack.buttons.undo: expected a button index 0..255 or -1 (none)");
  CHECK(error("[tracking.dtrack.buttons]\nback = 5\n") ==
        "room.toml: tracking.dtrack.buttons.back: expected one of trigger, pull_out, cursor_up, "
        "push_in, cursor_down, undo, redo");
  CHECK(error("[tracking.dtrack]\nhead = 1\n") ==
        "room.toml: tracking.dtrack.head: expected one of listen, multicast, "
        "multicast_interface, frame_rate_hz, head_body, wand_flystick, rotation, translation_m, "
        "buttons, cursor_axis");
  CHECK(error("[tracking.dtrack]\ncursor_axis = 32\n") ==
        "room.toml: tracking.dtrack.cursor_axis: expected an axis index 0..31 or -1 (none)");
  CHECK(error("[tracking]\ndtrack = 5\n") == "room.toml: tracking.dtrack: expected a table");
  // IPv6 groups and the other IPv4 group bounds.
  CHECK(load_string("[tracking.dtrack]\nmulticast = \"ff02::1:5\"\n", "a.toml").ok());
  CHECK(load_string("[tracking.dtrack]\nmulticast = \"224.0.0.1\"\n", "a.toml").ok());
  CHECK_FALSE(load_string("[tracking.dtrack]\nmulticast = \"240.0.0.1\"\n", "a.toml").ok());
  CHECK_FALSE(load_string("[tracking.dtrack]\nmulticast = \"239.0.0\"\n", "a.toml").ok());
}

TEST_CASE("[network] key_file names the session key's file; none by default") {
  auto none = load_file(IMC_SOURCE_DIR "/config/default.toml");
  REQUIRE(none.ok());
  CHECK(none.value().key_file.empty());
  auto keyed = load_string("[network]\nkey_file = \"/etc/imc/session.key\"\n", "room.toml");
  REQUIRE(keyed.ok());
  CHECK(keyed.value().key_file == "/etc/imc/session.key");
  auto bad = load_string("[network]\nkey_file = 7\n", "room.toml");
  CHECK(bad.error().message() == "room.toml: network.key_file: expected a string");
}

TEST_CASE("the [session] section: defaults, the bundled file, values and errors") {
  const Config defaults;
  CHECK(defaults.session_dir.empty());
  CHECK(defaults.session_wal_flush == "tick");
  CHECK(defaults.session_keyframe_commands == 300);
  CHECK(defaults.session_keep == 20);
  CHECK(defaults.session_max_total_mb == 2048);
  auto bundled = load_file(IMC_SOURCE_DIR "/config/default.toml");
  REQUIRE(bundled.ok());
  CHECK(bundled->session_dir.empty());
  CHECK(bundled->session_wal_flush == "tick");
  CHECK(bundled->session_keyframe_interval_s == 5.0);
  CHECK(bundled->session_keep == 20);
  auto set = load_string(
      "[session]\ndir = \"/var/lib/imc\"\nwal_flush = \"off\"\nkeyframe_interval_s = 2.5\n"
      "keyframe_commands = 50\nkeep = 3\nmax_total_mb = 100\n",
      "room.toml");
  REQUIRE(set.ok());
  CHECK(set->session_dir == "/var/lib/imc");
  CHECK(set->session_wal_flush == "off");
  CHECK(set->session_keyframe_interval_s == 2.5);
  CHECK(set->session_keyframe_commands == 50);
  CHECK(set->session_keep == 3);
  CHECK(set->session_max_total_mb == 100);
  CHECK(load_string("[session]\nwal_flush = \"sync\"\n", "room.toml").error().message() ==
        "room.toml: session.wal_flush: expected \"tick\" or \"off\", got sync");
  CHECK(load_string("[session]\nwal_sync_interval_ms = 70000\n", "room.toml").error().message() ==
        "room.toml: session.wal_sync_interval_ms: expected 0..60000 ms");
  CHECK(load_string("[session]\nkeep = 0\n", "room.toml").error().message() ==
        "room.toml: session.keep: expected 1 or more sessions");
  CHECK(load_string("[session]\nkeyframe_interval_s = 0\n", "room.toml").error().message() ==
        "room.toml: session.keyframe_interval_s: expected seconds in (0, 3600]");
}

TEST_CASE("[input]: the steady cursor is on by default, its values are checked") {
  auto loaded = load_file(IMC_SOURCE_DIR "/config/default.toml");
  REQUIRE(loaded.ok());
  const InputConfig& i = loaded.value().input;
  CHECK(i.filter);
  CHECK(i.surface_cursor);
  CHECK(i.min_cutoff_hz == 0.07);
  CHECK(i.beta_s_per_m == 15.0);
  CHECK(i.d_cutoff_hz == 1.0);
  CHECK(i.speed_floor_m_per_s == 0.12);
  // Absent [input]: the same defaults (new live sessions filter).
  auto bare = load_string("", "room.toml");
  REQUIRE(bare.ok());
  CHECK(bare.value().input.filter);
  auto off = load_string("[input]\nfilter = false\nbeta_s_per_m = 3\n", "room.toml");
  REQUIRE(off.ok());
  CHECK_FALSE(off.value().input.filter);
  CHECK(off.value().input.beta_s_per_m == 3.0);
  CHECK(load_string("[input]\nmin_cutoff_hz = 0\n", "room.toml").error().message() ==
        "room.toml: input.min_cutoff_hz: expected a frequency in (0, 100] Hz");
  CHECK(load_string("[input]\nfilter = 1\n", "room.toml").error().message() ==
        "room.toml: input.filter: expected a boolean");
  CHECK(load_string("[input]\nsmooth = true\n", "room.toml").error().message() ==
        "room.toml: input.smooth: expected one of filter, min_cutoff_hz, beta_s_per_m, "
        "d_cutoff_hz, speed_floor_m_per_s, surface_cursor");
}

TEST_CASE("[tools] selection: point by default, touch as the option, nothing else") {
  CHECK(load_string("", "room.toml").value().tool_selection == ToolSelectionMode::point);
  CHECK(load_string("[tools]\nselection = \"touch\"\n", "room.toml").value().tool_selection ==
        ToolSelectionMode::touch);
  CHECK(load_string("[tools]\nselection = \"grab\"\n", "room.toml").error().message() ==
        "room.toml: tools.selection: expected \"point\" or \"touch\", got \"grab\"");
}

TEST_CASE("[joystick]: the whole mapping, the dead zone and the cursor mode, exact errors") {
  const Config d = load_string("", "room.toml").value();
  CHECK(d.joystick_trigger_button == 0);
  CHECK(d.joystick_trigger_axis == -1);
  CHECK(d.joystick_trigger_dead_zone == 0.05);
  CHECK(d.joystick_cursor_axis == 1);
  CHECK_FALSE(d.joystick_cursor_rotation);
  const Config bundled = load_file(IMC_SOURCE_DIR "/config/default.toml").value();
  CHECK(bundled.joystick_pull_out_button == 1);
  CHECK(bundled.joystick_cursor_down_button == 4);
  CHECK_FALSE(bundled.joystick_cursor_rotation);
  const auto set = load_string(
      "[joystick]\ntrigger_button = -1\ntrigger_axis = 5\ntrigger_dead_zone = 0.1\n"
      "pull_out_button = 7\npush_in_button = 6\ncursor_up_button = -1\n"
      "cursor_down_button = -1\ncursor_axis = 3\naxis_threshold = 0.7\n"
      "cursor_mode = \"rotation\"\n",
      "room.toml");
  REQUIRE_MESSAGE(set.ok(), set.error());
  CHECK(set->joystick_trigger_button == -1);
  CHECK(set->joystick_trigger_axis == 5);
  CHECK(set->joystick_trigger_dead_zone == 0.1);
  CHECK(set->joystick_pull_out_button == 7);
  CHECK(set->joystick_push_in_button == 6);
  CHECK(set->joystick_cursor_axis == 3);
  CHECK(set->joystick_axis_threshold == 0.7);
  CHECK(set->joystick_cursor_rotation);
  CHECK(load_string("[joystick]\ntrigger_axis = 16\n", "room.toml").error().message() ==
        "room.toml: joystick.trigger_axis: expected an axis 0..15, or -1 for none");
  CHECK(load_string("[joystick]\ntrigger_dead_zone = 1.0\n", "room.toml").error().message() ==
        "room.toml: joystick.trigger_dead_zone: expected a share of the travel in [0, 1)");
  CHECK(load_string("[joystick]\ncursor_mode = \"wand\"\n", "room.toml").error().message() ==
        "room.toml: joystick.cursor_mode: expected \"eye_line\" or \"rotation\", got \"wand\"");
  CHECK(load_string("[joystick]\nhat = 1\n", "room.toml")
            .error()
            .message()
            .rfind("room.toml: joystick.hat: expected one of undo_button, redo_button", 0) == 0);
}
