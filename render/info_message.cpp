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

DecodedImage decode_image(const std::uint8_t* bytes, std::size_t size) {
  DecodedImage out;
  if (bytes == nullptr || size == 0) {
    out.error = "image: no bytes";
    return out;
  }
  if (size > std::size_t(std::numeric_limits<int>::max())) {
    out.error = "image: " + std::to_string(size) + " bytes is too large";
    return out;
  }
  int w = 0, h = 0, channels = 0;
  // Refuse before decoding what would not be drawn anyway (is_drawable: <= 4096 px).
  if (stbi_info_from_memory(bytes, int(size), &w, &h, &channels) == 0) {
    const char* why = stbi_failure_reason();
    out.error = std::string("image: ") + (why ? why : "unknown format");
    return out;
  }
  if (w <= 0 || h <= 0 || w > 4096 || h > 4096) {
    out.error = "image: " + std::to_string(w) + "x" + std::to_string(h) + " exceeds 4096x4096";
    return out;
  }
  unsigned char* data = stbi_load_from_memory(bytes, int(size), &w, &h, &channels, 4);
  if (data == nullptr) {
    const char* why = stbi_failure_reason();
    out.error = std::string("image: ") + (why ? why : "cannot decode");
    return out;
  }
  out.image.width = w;
  out.image.height = h;
  out.image.rgba.assign(data, data + std::size_t(w) * std::size_t(h) * 4);
  stbi_image_free(data);
  return out;
}

}  // namespace imc::render
