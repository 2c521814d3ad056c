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
