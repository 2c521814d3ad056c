// The info screen message: lines from text, fade-out by the caller's clock, fixed and
// endless messages, a new message restarting the clock, image bytes decoded or refused.
#include "render/info_message.h"

#include <cstdio>
#include <vector>

#include <doctest/doctest.h>
#include <stb_image_write.h>

namespace imc::render {

TEST_CASE("message text becomes at most three lines") {
  const InfoScreenState s = info_from_text("one\ntwo\nthree\nfour", {1, 0, 0}, 0.5f);
  REQUIRE(s.lines.size() == 3);
  CHECK(s.lines[0].text == "one");
  CHECK(s.lines[2].text == "three");
  CHECK(s.lines[1].color == glm::vec3(1, 0, 0));
  CHECK(s.opacity == 0.5f);
  CHECK(info_from_text("", {1, 1, 1}, 1.0f).lines.empty());
  CHECK(info_from_text("a\n", {1, 1, 1}, 1.0f).lines.size() == 2);
}

TEST_CASE("a message shows for its duration, then fades out over a second") {
  InfoFade fade;
  CHECK(fade.opacity(7, 3000, false, 10000) == 1.0f);  // first shown at t = 10 s
  CHECK(fade.opacity(7, 3000, false, 13000) == 1.0f);
  CHECK(fade.opacity(7, 3000, false, 13500) == doctest::Approx(0.5f));
  CHECK(fade.opacity(7, 3000, false, 14000) == 0.0f);
  CHECK(fade.opacity(7, 3000, false, 99000) == 0.0f);
  // A new message (another command's seq) starts its own clock.
  CHECK(fade.opacity(8, 3000, false, 99000) == 1.0f);
  CHECK(fade.opacity(8, 3000, false, 102500) == doctest::Approx(0.5f));
}

TEST_CASE("fixed messages and messages without a duration never fade") {
  InfoFade fade;
  CHECK(fade.opacity(1, 0, false, 0) == 1.0f);
  CHECK(fade.opacity(1, 0, false, 1000000) == 1.0f);
  CHECK(fade.opacity(2, 500, true, 0) == 1.0f);
  CHECK(fade.opacity(2, 500, true, 1000000) == 1.0f);
  // A clock that goes backwards does not make a message older.
  InfoFade back;
  back.opacity(3, 1000, false, 5000);
  CHECK(back.opacity(3, 1000, false, 100) == 1.0f);
}

TEST_CASE("image bytes decode to RGBA, garbage and empty input are reported") {
  std::vector<std::uint8_t> png;
  const std::uint8_t pixels[2 * 2 * 3] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(ctx);
        v->insert(v->end(), static_cast<std::uint8_t*>(data),
                  static_cast<std::uint8_t*>(data) + size);
      },
      &png, 2, 2, 3, pixels, 6);
  const auto decoded = decode_image(png.data(), png.size());
  REQUIRE_MESSAGE(decoded.ok(), decoded.error());
  const InfoImage& ok = decoded.value();
  CHECK(ok.width == 2);
  CHECK(ok.rgba.size() == 16);
  CHECK(int(ok.rgba[4 + 1]) == 255);  // the second pixel is green
  CHECK(int(ok.rgba[3]) == 255);      // opaque
  CHECK(is_drawable(ok));
  const std::uint8_t junk[] = {1, 2, 3, 4, 5, 6, 7, 8};
  CHECK(decode_image(junk, sizeof junk).error().message().rfind("image: ", 0) == 0);
  CHECK(decode_image(nullptr, 0).error().message() == "image: no bytes");
  // Truncated PNG: header present, data missing.
  CHECK_FALSE(decode_image(png.data(), 30).ok());
}

}  // namespace imc::render
