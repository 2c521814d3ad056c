// The paint palette and the landscape materials (see palette.h).
#include "room/palette.h"

namespace imc::room {

std::span<const PaletteColour> palette() {
  return kPalette;
}

Rgba landscape_weights(const Rgba& rgb) {
  std::size_t best = 0;
  float best_d = 0.0f;
  for (std::size_t m = 0; m < kMaterials; ++m) {
    float d = 0.0f;
    for (std::size_t k = 0; k < 3; ++k) {
      const float e = rgb[k] - kPalette[m].rgb[k];
      d += e * e;
    }
    if (m == 0 || d < best_d) best = m, best_d = d;
  }
  Rgba w{};
  w[best] = 1.0f;
  return w;
}

Rgba weights_colour(const Rgba& weights) {
  float sum = 0.0f;
  for (float w : weights) sum += w > 0.0f ? w : 0.0f;
  if (!(sum > 0.0f)) return kPalette[1].rgb;
  Rgba c{0.0f, 0.0f, 0.0f, 1.0f};
  for (std::size_t m = 0; m < kMaterials; ++m) {
    const float w = weights[m] > 0.0f ? weights[m] / sum : 0.0f;
    for (std::size_t k = 0; k < 3; ++k) c[k] += kPalette[m].rgb[k] * w;
  }
  return c;
}

std::optional<std::size_t> palette_index(const Rgba& rgb) {
  for (std::size_t i = 0; i < kPalette.size(); ++i)
    if (kPalette[i].rgb == rgb) return i;
  return std::nullopt;
}

}  // namespace imc::room
