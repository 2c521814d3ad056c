// RGBA8 images in memory: PNG read/write (stb) and the tolerance comparison the golden
// tests use. Plain values, no GL, no threads. Not on the replicated path.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"

namespace imc::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}
  std::uint8_t* at(int x, int y) { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
  const std::uint8_t* at(int x, int y) const {
    return &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
  }
};

// Errors name the file: "shot.png: cannot write PNG", "shot.png: image is 0x0 with 0 bytes".
base::Status write_png(const Image& image, const std::string& path);
// RGBA whatever the file's channels; errors name the file and stb's reason.
base::Result<Image> read_png(const std::string& path);

// How far two images are apart: the mean absolute difference of each channel (R, G,
// B, A), and the share of pixels where some channel differs by more than `threshold`.
struct ImageDiff {
  bool same_size = false;
  double mean_abs[4] = {0.0, 0.0, 0.0, 0.0};
  double max_mean_abs = 0.0;
  double fraction_over = 0.0;
};
ImageDiff compare(const Image& a, const Image& b, int threshold = 32);

}  // namespace imc::render
