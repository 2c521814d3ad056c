// imc-tracksim --window's --window-size and --record-interval: accepted values land in
// the WindowRun, refused ones name the flag and leave it as it was.
#include <doctest/doctest.h>

#include "tracksim/gui/window.h"

using namespace imc::tracksim::gui;

TEST_CASE("window options: --window-size WIDTHxHEIGHT, each 64..8192") {
  WindowRun run;
  REQUIRE(set_window_size(run, "640x480").ok());
  CHECK(run.width == 640);
  CHECK(run.height == 480);
  REQUIRE(set_window_size(run, "64x8192").ok());
  CHECK(run.width == 64);
  CHECK(run.height == 8192);
  for (const char* bad :
       {"10x10", "640", "640x", "x480", "640x480x2", "640 x480", "8193x600", "axb", ""}) {
    CAPTURE(bad);
    const auto set = set_window_size(run, bad);
    REQUIRE_FALSE(set.ok());
    CHECK(set.error().message() == std::string("--window-size: expected WIDTHxHEIGHT, each "
                                               "64..8192, got '") +
                                       bad + "'");
    CHECK(run.width == 64);
  }
}

TEST_CASE("window options: --record-interval is a multiple of the drive's 0.01 s step") {
  WindowRun run;
  REQUIRE(set_record_interval(run, 0.25).ok());
  CHECK(run.record_interval_s == 0.25);
  REQUIRE(set_record_interval(run, 0.07).ok());  // 7.000000000000001 steps: within 1e-6
  const auto set = set_record_interval(run, 0.015);
  REQUIRE_FALSE(set.ok());
  CHECK(set.error().message() == "--record-interval: 0.015000 s is not a multiple of 0.01 s");
  CHECK(run.record_interval_s == 0.07);
}
