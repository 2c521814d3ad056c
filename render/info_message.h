// Turns the Scene's info screen message (one text, a colour, a display duration, the
// sequence number of the command that set it, optional image bytes) into what
// build_info_screen draws: up to three lines split at '\n', and the fade-out of thesis
// §2.3.2 timed by the caller's clock (the Scene holds no time, DESIGN.md §4).
// One InfoFade per view; single-threaded. Not on the replicated path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "base/error.h"
#include "render/image.h"
#include "render/view_state.h"

namespace imc::render {

// Full opacity for `duration_ms` after the message first shows, then a linear fade of
// kFadeMs to nothing; duration 0 (or a fixed message) never fades.
class InfoFade {
 public:
  static constexpr std::uint64_t kFadeMs = 1000;
  float opacity(std::uint64_t message_seq, std::uint32_t duration_ms, bool fixed,
                std::uint64_t now_ms);

 private:
  bool seen_ = false;
  std::uint64_t seq_ = 0;
  std::uint64_t shown_at_ms_ = 0;
};

// Lines of `text` split at '\n' (at most three; the rest are dropped), all in `color`.
InfoScreenState info_from_text(const std::string& text, glm::vec3 color, float opacity);

// PNG (or any stb_image format) bytes -> an InfoImage; errors name the reason
// ("image: no bytes", "image: 5000x10 exceeds 4096x4096", "image: <stb's reason>").
base::Result<InfoImage> decode_image(const std::uint8_t* bytes, std::size_t size);

}  // namespace imc::render
