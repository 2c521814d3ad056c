// The paint palette: sixteen distinct colours, the four materials first, and the
// landscape's nearest-material weights.
#include <doctest/doctest.h>

#include <set>
#include <string>

#include "room/palette.h"

namespace imc::room {
namespace {

TEST_CASE("palette: sixteen named, distinct, opaque colours in 0..1, the materials first") {
  const auto p = palette();
  REQUIRE(p.size() == 16);
  std::set<std::string> names;
  std::set<Rgba> colours;
  for (const PaletteColour& c : p) {
    CAPTURE(c.name);
    CHECK(names.insert(std::string(c.name)).second);
    CHECK(colours.insert(c.rgb).second);
    for (int k = 0; k < 3; ++k) CHECK((c.rgb[k] >= 0.0f && c.rgb[k] <= 1.0f));
    CHECK(c.rgb[3] == 1.0f);
  }
  CHECK(p[0].name == "sand");
  CHECK(p[1].name == "grass");
  CHECK(p[2].name == "rock");
  CHECK(p[3].name == "snow");
}

TEST_CASE("palette: a colour paints a landscape with the nearest material, one-hot") {
  CHECK(landscape_weights(kPalette[0].rgb) == Rgba{1, 0, 0, 0});
  CHECK(landscape_weights(kPalette[1].rgb) == Rgba{0, 1, 0, 0});
  CHECK(landscape_weights(kPalette[2].rgb) == Rgba{0, 0, 1, 0});
  CHECK(landscape_weights(kPalette[3].rgb) == Rgba{0, 0, 0, 1});
  CHECK(landscape_weights({1, 1, 1, 1}) == Rgba{0, 0, 0, 1});            // white: snow
  CHECK(landscape_weights({0.1f, 0.4f, 0.15f, 1}) == Rgba{0, 1, 0, 0});  // dark green: grass
  CHECK(landscape_weights({0.9f, 0.1f, 0.1f, 1}) == Rgba{0, 0, 1, 0});   // red: rock
  // Equidistant from every material (none is): the lowest index wins a tie.
  CHECK(landscape_weights(kPalette[0].rgb)[0] == 1.0f);
}

TEST_CASE("palette: weights show as the mean of their materials' colours") {
  CHECK(weights_colour({0, 1, 0, 0}) == kPalette[1].rgb);
  CHECK(weights_colour({0, 0, 0, 0}) == kPalette[1].rgb);  // as the renderer: plain grass
  const Rgba half = weights_colour({1, 0, 0, 1});
  CHECK(half[0] == doctest::Approx((0.9f + 0.95f) / 2));
  CHECK(half[3] == 1.0f);
}

TEST_CASE("palette: the index of a palette colour, none for others") {
  CHECK(palette_index(kPalette[7].rgb) == 7u);
  CHECK_FALSE(palette_index({0.5f, 0.5f, 0.5f, 1}).has_value());
}

}  // namespace
}  // namespace imc::room
