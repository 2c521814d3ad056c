// imc-tracksim --window: a GLFW window with the simplified room seen from an overview
// camera (left) and through the glasses (right), the glasses and the joystick driven
// by the keyboard (tracksim/drive.h) or played from a script; the
// tracking server answers with what the window shows. Only in builds with render/
// (IMC_WITH_RENDER). The window runs on the main thread, the server on its own
// io_context thread; they share one frame under a mutex.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "base/error.h"
#include "config/config.h"
#include "tracksim/script.h"

namespace imc::tracksim::gui {

struct WindowRun {
  std::string bind;
  std::uint16_t port = 0;
  int width = 1280, height = 600;
  double exit_after_s = 0.0;        // 0: until the window is closed or a signal comes
  std::string record_script_path;   // empty: no recording
  double record_interval_s = 0.1;   // between waypoints; a multiple of the 10 ms drive step
  std::string screenshot_path;      // written when the window closes (and on F12)
  protocol::SampleSource playback;  // set: show and serve this motion, keys only Esc/F12
  std::string playback_name;
};

// `--window-size WIDTHxHEIGHT` (each 64..8192) into run.width and run.height, and
// `--record-interval S` (a multiple of the drive's 0.01 s step) into
// run.record_interval_s; errors name the flag ("--window-size: expected WIDTHxHEIGHT,
// each 64..8192, got '10x10'"), and leave `run` as it was.
[[nodiscard]] base::Status set_window_size(WindowRun& run, std::string_view width_x_height);
[[nodiscard]] base::Status set_record_interval(WindowRun& run, double interval_s);

// Runs until the window closes: 0, or 1 when the server, window or files failed and 2
// when the window cannot be made (message on stderr: "imc-tracksim: --window: ...").
int run_window(const WindowRun& run, const config::Config& config);

}  // namespace imc::tracksim::gui
