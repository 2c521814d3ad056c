#include "render/textures.h"

#include <algorithm>
#include <cmath>

#include <epoxy/gl.h>
#include <stb_perlin.h>
#include <glm/glm.hpp>

#include "room/palette.h"

namespace imc::render {

namespace {
// Fractal noise in [0,1], tiling with period `size` pixels.
float fbm(float x, float y, int size, int base_period, int octaves, int seed) {
  float sum = 0.0f, amp = 0.5f, norm = 0.0f;
  int period = base_period;
  for (int o = 0; o < octaves; ++o) {
    const float s = float(period) / float(size);
    sum += amp * stb_perlin_noise3_seed(x * s, y * s, 0.5f, period, period, 0, seed + o);
    norm += amp;
    amp *= 0.5f;
    period *= 2;
  }
  return std::clamp(0.5f + 0.5f * sum / norm * 1.6f, 0.0f, 1.0f);
}

glm::vec3 mixc(glm::vec3 a, glm::vec3 b, float t) {
  return a + (b - a) * t;
}
}  // namespace

glm::vec3 material_colour(Material material) {
  // The palette's first four entries are the materials (room/palette.h), so a palette
  // tool and the texture it paints on a landscape look alike.
  auto at = [](std::size_t i) {
    const room::Rgba& c = room::kPalette[i].rgb;
    return glm::vec3(c[0], c[1], c[2]);
  };
  switch (material) {
    case Material::sand:
      return at(0);
    case Material::grass:
      return at(1);
    case Material::rock:
      return at(2);
    case Material::snow:
      return at(3);
    case Material::detail:
    case Material::floor_tiles:
      break;
  }
  return glm::vec3(0.5f);
}

Image make_texture(Material material, int size) {
  if (size < 16 || size > 1024 || (size & (size - 1)) != 0) return Image();
  Image img(size, size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float fx = float(x), fy = float(y);
      glm::vec3 c(1.0f);
      switch (material) {
        case Material::detail: {
          const float n = fbm(fx, fy, size, 8, 4, 1);
          c = glm::vec3(0.78f + 0.22f * n);
          break;
        }
        case Material::sand: {
          const float n = fbm(fx, fy, size, 16, 4, 11);
          c = mixc({0.76f, 0.66f, 0.45f}, {0.93f, 0.85f, 0.62f}, n);
          break;
        }
        case Material::grass: {
          const float n = fbm(fx, fy, size, 32, 3, 21);
          c = mixc({0.18f, 0.38f, 0.10f}, {0.42f, 0.62f, 0.20f}, n);
          break;
        }
        case Material::rock: {
          const float n = fbm(fx, fy, size, 4, 5, 31);
          const float cracks = std::fabs(fbm(fx, fy, size, 8, 2, 37) - 0.5f) < 0.03f ? 0.6f : 1.0f;
          c = mixc({0.32f, 0.30f, 0.29f}, {0.62f, 0.60f, 0.57f}, n) * cracks;
          break;
        }
        case Material::snow: {
          const float n = fbm(fx, fy, size, 8, 3, 41);
          c = mixc({0.82f, 0.86f, 0.93f}, {0.98f, 0.99f, 1.0f}, n);
          break;
        }
        case Material::floor_tiles: {
          const int tile = size / 4;
          const bool grout = (x % tile) < 2 || (y % tile) < 2;
          const bool dark = ((x / tile) + (y / tile)) % 2 == 0;
          const float n = fbm(fx, fy, size, 16, 3, 51);
          c = grout ? glm::vec3(0.25f)
                    : (dark ? glm::vec3(0.48f, 0.45f, 0.42f) : glm::vec3(0.62f, 0.59f, 0.55f));
          c *= 0.9f + 0.1f * n;
          break;
        }
      }
      std::uint8_t* p = img.at(x, y);
      for (int i = 0; i < 3; ++i)
        p[i] = static_cast<std::uint8_t>(std::lround(std::clamp(c[i], 0.0f, 1.0f) * 255.0f));
      p[3] = 255;
    }
  }
  return img;
}

GlTexture::GlTexture(const Image& image) {
  glGenTextures(1, &id_);
  replace(image);
}

GlTexture::~GlTexture() {
  glDeleteTextures(1, &id_);
}

void GlTexture::replace(const Image& image) {
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const bool empty = image.width <= 0 || image.height <= 0;
  const std::uint8_t white[4] = {255, 255, 255, 255};
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, empty ? 1 : image.width, empty ? 1 : image.height, 0,
               GL_RGBA, GL_UNSIGNED_BYTE, empty ? white : image.rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
}

void GlTexture::bind(int unit) const {
  glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
  glBindTexture(GL_TEXTURE_2D, id_);
}

}  // namespace imc::render
