#include "render/surface_buffers.h"

#include <algorithm>

#include <epoxy/gl.h>

namespace imc::render {

void SurfaceArrays::resize(std::size_t corners) {
  positions.resize(corners, glm::vec3(0.0f));
  normals.resize(corners, glm::vec3(0.0f, 1.0f, 0.0f));
  colors.resize(corners, glm::vec4(1.0f));
  uvs.resize(corners, glm::vec2(0.0f));
}

SurfaceBuffers::SurfaceBuffers() {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(4, vbo_);
  glBindVertexArray(vao_);
  const GLint sizes[4] = {3, 3, 4, 2};
  for (GLuint i = 0; i < 4; ++i) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo_[i]);
    glEnableVertexAttribArray(i);
    glVertexAttribPointer(i, sizes[i], GL_FLOAT, GL_FALSE, 0, nullptr);
  }
  glBindVertexArray(0);
}

SurfaceBuffers::~SurfaceBuffers() {
  glDeleteBuffers(4, vbo_);
  glDeleteVertexArrays(1, &vao_);
}

namespace {
template <class T>
std::size_t send_all(GLuint vbo, const std::vector<T>& v) {
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  const std::size_t bytes = v.size() * sizeof(T);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), v.empty() ? nullptr : v.data(),
               GL_DYNAMIC_DRAW);
  return bytes;
}

template <class T>
std::size_t send_range(GLuint vbo, const std::vector<T>& v, CornerRange r) {
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  const std::size_t bytes = r.count * sizeof(T);
  glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(r.first * sizeof(T)),
                  static_cast<GLsizeiptr>(bytes), v.data() + r.first);
  return bytes;
}
}  // namespace

void SurfaceBuffers::upload_all(const SurfaceArrays& a) {
  corners_ = a.corners();
  stats_.position_bytes += send_all(vbo_[0], a.positions);
  stats_.normal_bytes += send_all(vbo_[1], a.normals);
  stats_.color_bytes += send_all(vbo_[2], a.colors);
  stats_.uv_bytes += send_all(vbo_[3], a.uvs);
  stats_.calls += 4;
}

void SurfaceBuffers::update(const SurfaceArrays& a, std::uint8_t mask,
                            std::span<const CornerRange> ranges) {
  const std::size_t limit = std::min(corners_, a.corners());
  for (CornerRange r : ranges) {
    if (r.first >= limit) continue;
    r.count = std::min(r.count, limit - r.first);
    if (r.count == 0) continue;
    if (mask & std::uint8_t(SurfaceAttribute::position))
      stats_.position_bytes += send_range(vbo_[0], a.positions, r);
    if (mask & std::uint8_t(SurfaceAttribute::normal))
      stats_.normal_bytes += send_range(vbo_[1], a.normals, r);
    if (mask & std::uint8_t(SurfaceAttribute::color))
      stats_.color_bytes += send_range(vbo_[2], a.colors, r);
    if (mask & std::uint8_t(SurfaceAttribute::uv)) stats_.uv_bytes += send_range(vbo_[3], a.uvs, r);
    stats_.calls += 1;
  }
}

void SurfaceBuffers::draw() const {
  if (corners_ == 0) return;
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(corners_));
  glBindVertexArray(0);
}

std::vector<float> SurfaceBuffers::read_back(SurfaceAttribute attribute) const {
  int index = 0, width = 3;
  switch (attribute) {
    case SurfaceAttribute::position:
      index = 0;
      width = 3;
      break;
    case SurfaceAttribute::normal:
      index = 1;
      width = 3;
      break;
    case SurfaceAttribute::color:
      index = 2;
      width = 4;
      break;
    case SurfaceAttribute::uv:
      index = 3;
      width = 2;
      break;
  }
  std::vector<float> out(corners_ * static_cast<std::size_t>(width));
  glBindBuffer(GL_ARRAY_BUFFER, vbo_[index]);
  glGetBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(out.size() * sizeof(float)),
                     out.data());
  return out;
}

std::vector<CornerRange> face_ranges(std::vector<std::uint32_t> faces) {
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  std::vector<CornerRange> out;
  for (std::uint32_t f : faces) {
    const std::size_t first = std::size_t(f) * 3;
    if (!out.empty() && out.back().first + out.back().count == first) {
      out.back().count += 3;
    } else {
      out.push_back({first, 3});
    }
  }
  return out;
}

}  // namespace imc::render
