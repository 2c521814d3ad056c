#include "render/image.h"

#include <algorithm>
#include <cstdlib>
#include <string_view>

#include <stb_image.h>
#include <stb_image_write.h>

namespace imc::render {

base::Status write_png(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    return base::Error{base::ErrorKind::invalid_argument,
                       path,
                       {},
                       "image is " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + " with " +
                           std::to_string(image.rgba.size()) + " bytes"};
  }
  if (stbi_write_png(path.c_str(), image.width, image.height, 4, image.rgba.data(),
                     image.width * 4) == 0) {
    return base::Error{base::ErrorKind::io, path, {}, "cannot write PNG"};
  }
  return base::Ok{};
}

base::Result<Image> read_png(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (data == nullptr) {
    const char* why = stbi_failure_reason();
    const bool unopened = why == nullptr || std::string_view(why) == "can't fopen";
    return base::Error{unopened ? base::ErrorKind::io : base::ErrorKind::bad_value,
                       path,
                       {},
                       why != nullptr ? why : "cannot read"};
  }
  Image image(w, h);
  std::copy(data, data + static_cast<std::size_t>(w) * h * 4, image.rgba.begin());
  stbi_image_free(data);
  return image;
}

ImageDiff compare(const Image& a, const Image& b, int threshold) {
  ImageDiff d;
  d.same_size = a.width == b.width && a.height == b.height && a.rgba.size() == b.rgba.size();
  if (!d.same_size || a.rgba.empty()) return d;
  double sum[4] = {0, 0, 0, 0};
  std::size_t over = 0;
  const std::size_t pixels = a.rgba.size() / 4;
  for (std::size_t p = 0; p < pixels; ++p) {
    bool differs = false;
    for (int c = 0; c < 4; ++c) {
      const int delta = std::abs(int(a.rgba[p * 4 + c]) - int(b.rgba[p * 4 + c]));
      sum[c] += delta;
      differs = differs || delta > threshold;
    }
    over += differs ? 1 : 0;
  }
  for (int c = 0; c < 4; ++c) {
    d.mean_abs[c] = sum[c] / static_cast<double>(pixels);
    d.max_mean_abs = std::max(d.max_mean_abs, d.mean_abs[c]);
  }
  d.fraction_over = static_cast<double>(over) / static_cast<double>(pixels);
  return d;
}

}  // namespace imc::render
