// The paint palette (issue 14 item 2): sixteen named RGB colours that paint blobs and
// pipes, and the landscape's four materials (thesis §2.4.3: sand, grass, rock, snow),
// which are the palette's first four entries. A landscape vertex colour is not RGB but
// four texture-blend weights (r sand, g grass, b rock, a snow); landscape_weights() maps
// a colour to the material nearest to it. Constant data and pure functions built from
// + - * only, so the master may use them on its input path (docs/architecture.md §4).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

#include "room/tool_shelf.h"

namespace imc::room {

inline constexpr std::size_t kPaletteColours = 16;
inline constexpr std::size_t kMaterials = 4;  // palette entries 0..3: sand, grass, rock, snow

struct PaletteColour {
  std::string_view name;
  Rgba rgb;  // linear, alpha 1
};

inline constexpr std::array<PaletteColour, kPaletteColours> kPalette = {{
    {"sand", {0.9f, 0.8f, 0.55f, 1.0f}},
    {"grass", {0.3f, 0.6f, 0.2f, 1.0f}},
    {"rock", {0.5f, 0.48f, 0.45f, 1.0f}},
    {"snow", {0.95f, 0.97f, 1.0f, 1.0f}},
    {"red", {0.9f, 0.1f, 0.1f, 1.0f}},
    {"orange", {1.0f, 0.55f, 0.1f, 1.0f}},
    {"yellow", {1.0f, 0.9f, 0.15f, 1.0f}},
    {"lime", {0.6f, 0.9f, 0.2f, 1.0f}},
    {"dark green", {0.1f, 0.4f, 0.15f, 1.0f}},
    {"cyan", {0.2f, 0.8f, 0.85f, 1.0f}},
    {"blue", {0.15f, 0.3f, 0.9f, 1.0f}},
    {"purple", {0.55f, 0.25f, 0.8f, 1.0f}},
    {"pink", {1.0f, 0.55f, 0.75f, 1.0f}},
    {"brown", {0.5f, 0.3f, 0.15f, 1.0f}},
    {"black", {0.05f, 0.05f, 0.05f, 1.0f}},
    {"white", {1.0f, 1.0f, 1.0f, 1.0f}},
}};

[[nodiscard]] std::span<const PaletteColour> palette();

// The weights of the material whose palette colour is nearest to `rgb` (squared
// distance over r, g, b; ties go to the lower index), one-hot: {1,0,0,0} is sand.
[[nodiscard]] Rgba landscape_weights(const Rgba& rgb);

// The RGB colour a weight vector shows (the weighted mean of the material colours;
// plain grass for all-zero weights, as the renderer draws them).
[[nodiscard]] Rgba weights_colour(const Rgba& weights);

// The palette index of exactly this colour, if it is one.
[[nodiscard]] std::optional<std::size_t> palette_index(const Rgba& rgb);

}  // namespace imc::room
