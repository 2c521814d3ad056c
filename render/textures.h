// Procedural textures (generated in code, nothing shipped): the repeating detail
// texture of thesis §2.2.4, the four terrain materials of §3.5.6 (sand, grass, rock,
// snow) and the floor tiles. Generation is pure and seeded (tileable value noise from
// stb_perlin); GlTexture owns a GL texture and needs its context current.
// Not on the replicated path.
#pragma once

#include <glm/glm.hpp>

#include "render/image.h"

namespace imc::render {

enum class Material { detail, sand, grass, rock, snow, floor_tiles };

// A size x size tileable texture (size a power of two, 16..1024; else an empty image).
Image make_texture(Material material, int size = 256);

// A terrain material as one colour: how the shelf's landscape palette tools show the
// material they select (sand, grass, rock, snow); other materials give mid grey.
glm::vec3 material_colour(Material material);

class GlTexture {
 public:
  // Repeat wrapping, mipmapped trilinear filtering.
  explicit GlTexture(const Image& image);
  ~GlTexture();
  GlTexture(const GlTexture&) = delete;
  GlTexture& operator=(const GlTexture&) = delete;
  void bind(int unit) const;
  void replace(const Image& image);  // new contents, same object

 private:
  unsigned id_ = 0;
};

}  // namespace imc::render
