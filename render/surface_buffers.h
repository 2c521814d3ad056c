// The mesh on the GPU: one vertex buffer per attribute (position, normal, colour, uv),
// three corners per face slot, so a colour-only change rewrites only colour bytes and
// a local edit only the corner ranges it touched. Deleted face slots are degenerate
// (all corners at the origin) and rasterise nothing. Owns its GL objects; needs the
// context current. Not on the replicated path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace imc::render {

// CPU mirror: element i is corner i (face slot i / 3).
struct SurfaceArrays {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec4> colors;
  std::vector<glm::vec2> uvs;
  std::size_t corners() const { return positions.size(); }
  void resize(std::size_t corners);
};

enum class SurfaceAttribute : std::uint8_t { position = 1, normal = 2, color = 4, uv = 8 };
constexpr std::uint8_t kAllAttributes = 15;

struct CornerRange {
  std::size_t first = 0;  // corner index
  std::size_t count = 0;
};

// Bytes sent to the GPU, per attribute, since the last reset (for tests and benchmarks).
struct UploadStats {
  std::size_t position_bytes = 0, normal_bytes = 0, color_bytes = 0, uv_bytes = 0;
  std::size_t calls = 0;
  std::size_t total() const { return position_bytes + normal_bytes + color_bytes + uv_bytes; }
};

class SurfaceBuffers {
 public:
  SurfaceBuffers();
  ~SurfaceBuffers();
  SurfaceBuffers(const SurfaceBuffers&) = delete;
  SurfaceBuffers& operator=(const SurfaceBuffers&) = delete;

  // Reallocates every buffer at arrays.corners() and sends everything.
  void upload_all(const SurfaceArrays& arrays);
  // Sends the given corner ranges of the attributes in `mask` (SurfaceAttribute bits).
  // Ranges must lie inside the allocated size (clipped otherwise).
  void update(const SurfaceArrays& arrays, std::uint8_t mask, std::span<const CornerRange> ranges);

  void draw() const;
  std::size_t corners() const { return corners_; }
  // The GPU copy of one attribute as floats (glGetBufferSubData), for tests.
  std::vector<float> read_back(SurfaceAttribute attribute) const;
  const UploadStats& stats() const { return stats_; }
  void reset_stats() { stats_ = {}; }

 private:
  unsigned vao_ = 0;
  unsigned vbo_[4] = {0, 0, 0, 0};
  std::size_t corners_ = 0;
  UploadStats stats_;
};

// Sorted, merged runs of whole faces (3 corners each) from a list of face slots.
std::vector<CornerRange> face_ranges(std::vector<std::uint32_t> face_slots);

}  // namespace imc::render
