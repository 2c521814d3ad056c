// imc-tracksim --window's option values (window.h), checked before the window opens.
#include <cmath>
#include <exception>
#include <string>

#include "tracksim/gui/window.h"

namespace imc::tracksim::gui {

namespace {

// "WIDTHxHEIGHT", each 64..8192 (std::stoi's reading of each number).
bool parse_size(const std::string& text, int& width, int& height) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  try {
    std::size_t used = 0;
    width = std::stoi(text.substr(0, x), &used);
    if (used != x) return false;
    height = std::stoi(text.substr(x + 1), &used);
    if (used != text.size() - x - 1) return false;
  } catch (const std::exception&) {
    return false;
  }
  return width >= 64 && width <= 8192 && height >= 64 && height <= 8192;
}

}  // namespace

base::Status set_window_size(WindowRun& run, std::string_view text) {
  int width = 0, height = 0;
  if (!parse_size(std::string(text), width, height)) {
    return base::Error{base::ErrorKind::invalid_argument,
                       "--window-size",
                       {},
                       "expected WIDTHxHEIGHT, each 64..8192, got '" + std::string(text) + "'"};
  }
  run.width = width;
  run.height = height;
  return base::Ok{};
}

base::Status set_record_interval(WindowRun& run, double interval_s) {
  const double steps = interval_s * 100.0;
  if (std::fabs(steps - std::round(steps)) > 1e-6) {
    return base::Error{base::ErrorKind::invalid_argument,
                       "--record-interval",
                       {},
                       std::to_string(interval_s) + " s is not a multiple of 0.01 s"};
  }
  run.record_interval_s = interval_s;
  return base::Ok{};
}

}  // namespace imc::tracksim::gui
