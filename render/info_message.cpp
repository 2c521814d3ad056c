#include "render/info_message.h"

#include <algorithm>
#include <limits>

#include <stb_image.h>

namespace imc::render {

float InfoFade::opacity(std::uint64_t seq, std::uint32_t duration_ms, bool fixed,
                        std::uint64_t now_ms) {
  if (!seen_ || seq != seq_) {
    seen_ = true;
    seq_ = seq;
    shown_at_ms_ = now_ms;
  }
  if (fixed || duration_ms == 0) return 1.0f;
  const std::uint64_t age = now_ms >= shown_at_ms_ ? now_ms - shown_at_ms_ : 0;
  if (age <= duration_ms) return 1.0f;
  const std::uint64_t fading = age - duration_ms;
  if (fading >= kFadeMs) return 0.0f;
  return 1.0f - float(fading) / float(kFadeMs);
}

InfoScreenState info_from_text(const std::string& text, glm::vec3 color, float opacity) {
  InfoScreenState s;
  s.opacity = opacity;
  std::size_t start = 0;
  while (s.lines.size() < 3 && start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    s.lines.push_back({text.substr(start, end - start), color});
    if (end == text.size()) break;
    start = end + 1;
  }
  if (text.empty()) s.lines.clear();
  return s;
}

base::Result<InfoImage> decode_image(const std::uint8_t* bytes, std::size_t size) {
  const auto bad = [](base::ErrorKind kind, std::string what) {
    return base::Error{kind, "image", {}, std::move(what)};
  };
  if (bytes == nullptr || size == 0) return bad(base::ErrorKind::invalid_argument, "no bytes");
  if (size > std::size_t(std::numeric_limits<int>::max()))
    return bad(base::ErrorKind::over_limit, std::to_string(size) + " bytes is too large");
  int w = 0, h = 0, channels = 0;
  // Refuse before decoding what would not be drawn anyway (is_drawable: <= 4096 px).
  if (stbi_info_from_memory(bytes, int(size), &w, &h, &channels) == 0) {
    const char* why = stbi_failure_reason();
    return bad(base::ErrorKind::unsupported, why ? why : "unknown format");
  }
  if (w <= 0 || h <= 0 || w > 4096 || h > 4096) {
    return bad(base::ErrorKind::over_limit,
               std::to_string(w) + "x" + std::to_string(h) + " exceeds 4096x4096");
  }
  unsigned char* data = stbi_load_from_memory(bytes, int(size), &w, &h, &channels, 4);
  if (data == nullptr) {
    const char* why = stbi_failure_reason();
    return bad(base::ErrorKind::bad_value, why ? why : "cannot decode");
  }
  InfoImage image;
  image.width = w;
  image.height = h;
  image.rgba.assign(data, data + std::size_t(w) * std::size_t(h) * 4);
  stbi_image_free(data);
  return image;
}

}  // namespace imc::render
