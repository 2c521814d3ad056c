// One hidden GL context per test binary (creating contexts is slow on llvmpipe), the
// output folder for screenshots, and the golden-image check with its tolerance.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "render/image.h"
#include "render/offscreen.h"

namespace imc::render::test {

inline Offscreen& offscreen() {
  static base::Result<std::unique_ptr<Offscreen>> created = Offscreen::create();
  REQUIRE_MESSAGE(created.ok(), created.error());
  return *created.value();
}

inline std::string output_dir() {
  const std::string dir = std::string(IMC_BINARY_DIR) + "/render_out";
  std::filesystem::create_directories(dir);
  return dir;
}

// Golden tolerance: every channel's mean absolute difference <= 2 (of 255), and at most
// 0.5% of the pixels with a channel differing by more than 32.
constexpr double kMaxMeanAbs = 2.0;
constexpr double kMaxFractionOver = 0.005;

// Writes `image` to render_out/NAME.png, then compares it with GOLDEN_DIR/NAME.png (a
// folder of the source tree; the test folder's golden/), or replaces the golden when
// IMC_UPDATE_GOLDEN=1.
inline void check_golden(const Image& image, const std::string& name,
                         const std::string& golden_dir = "tests/render/golden") {
  const std::string out = output_dir() + "/" + name + ".png";
  CHECK(write_png(image, out).ok());
  const std::string golden = std::string(IMC_SOURCE_DIR) + "/" + golden_dir + "/" + name + ".png";
  const char* update = std::getenv("IMC_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    CHECK(write_png(image, golden).ok());
    MESSAGE("golden updated: " << golden);
    return;
  }
  const auto expected = read_png(golden);
  REQUIRE_MESSAGE(expected.ok(), expected.error() << " (IMC_UPDATE_GOLDEN=1 writes it)");
  const ImageDiff d = compare(image, expected.value());
  CAPTURE(name);
  CAPTURE(d.mean_abs[0]);
  CAPTURE(d.mean_abs[1]);
  CAPTURE(d.mean_abs[2]);
  CAPTURE(d.fraction_over);
  REQUIRE(d.same_size);
  CHECK(d.max_mean_abs <= kMaxMeanAbs);
  CHECK(d.fraction_over <= kMaxFractionOver);
}

}  // namespace imc::render::test
