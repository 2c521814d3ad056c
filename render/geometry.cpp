#include "render/geometry.h"

#include <cmath>
#include <cstddef>

#include <epoxy/gl.h>

namespace imc::render {

namespace {
constexpr float kPi = 3.14159265358979f;

void push(Triangles& out, const glm::mat4& m, const glm::mat3& nm, glm::vec3 p, glm::vec3 n,
          glm::vec4 c, glm::vec2 uv) {
  out.push_back({glm::vec3(m * glm::vec4(p, 1.0f)), glm::normalize(nm * n), c, uv});
}

glm::mat3 normal_matrix(const glm::mat4& m) {
  return glm::transpose(glm::inverse(glm::mat3(m)));
}
}  // namespace

void add_quad(Triangles& out, glm::vec3 o, glm::vec3 u, glm::vec3 v, glm::vec4 c, glm::vec2 s) {
  const glm::vec3 n = glm::normalize(glm::cross(u, v));
  const Vertex a{o, n, c, {0, 0}}, b{o + u, n, c, {s.x, 0}}, d{o + u + v, n, c, s},
      e{o + v, n, c, {0, s.y}};
  out.insert(out.end(), {a, b, d, a, d, e});
}

void add_box(Triangles& out, const glm::mat4& m, glm::vec4 c) {
  const glm::mat3 nm = normal_matrix(m);
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      glm::vec3 n(0.0f), u(0.0f), v(0.0f);
      n[axis] = sign;
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      if (sign < 0.0f) std::swap(u, v);
      const glm::vec3 o = n * 0.5f - (u + v) * 0.5f;
      const glm::vec3 corners[4] = {o, o + u, o + u + v, o + v};
      const glm::vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (int i : {0, 1, 2, 0, 2, 3}) push(out, m, nm, corners[i], n, c, uvs[i]);
    }
  }
}

void add_cylinder(Triangles& out, const glm::mat4& m, glm::vec4 c, int segments) {
  const glm::mat3 nm = normal_matrix(m);
  for (int i = 0; i < segments; ++i) {
    const float a0 = 2.0f * kPi * float(i) / float(segments);
    const float a1 = 2.0f * kPi * float(i + 1) / float(segments);
    const glm::vec3 d0(std::cos(a0), 0.0f, -std::sin(a0)), d1(std::cos(a1), 0.0f, -std::sin(a1));
    const glm::vec3 lo0 = d0 * 0.5f - glm::vec3(0, 0.5f, 0),
                    lo1 = d1 * 0.5f - glm::vec3(0, 0.5f, 0);
    const glm::vec3 hi0 = lo0 + glm::vec3(0, 1, 0), hi1 = lo1 + glm::vec3(0, 1, 0);
    const float t0 = float(i) / float(segments), t1 = float(i + 1) / float(segments);
    push(out, m, nm, lo0, d0, c, {t0, 0});
    push(out, m, nm, lo1, d1, c, {t1, 0});
    push(out, m, nm, hi1, d1, c, {t1, 1});
    push(out, m, nm, lo0, d0, c, {t0, 0});
    push(out, m, nm, hi1, d1, c, {t1, 1});
    push(out, m, nm, hi0, d0, c, {t0, 1});
    const glm::vec3 up(0, 1, 0);
    push(out, m, nm, glm::vec3(0, 0.5f, 0), up, c, {0.5f, 0.5f});
    push(out, m, nm, hi0, up, c, {t0, 1});
    push(out, m, nm, hi1, up, c, {t1, 1});
    push(out, m, nm, glm::vec3(0, -0.5f, 0), -up, c, {0.5f, 0.5f});
    push(out, m, nm, lo1, -up, c, {t1, 0});
    push(out, m, nm, lo0, -up, c, {t0, 0});
  }
}

void add_sphere(Triangles& out, const glm::mat4& m, glm::vec4 c, int rings, int segments) {
  const glm::mat3 nm = normal_matrix(m);
  auto dir = [&](int r, int s) {
    const float theta = kPi * float(r) / float(rings);
    const float phi = 2.0f * kPi * float(s) / float(segments);
    return glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                     -std::sin(theta) * std::sin(phi));
  };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const glm::vec3 a = dir(r, s), b = dir(r + 1, s), d = dir(r + 1, s + 1), e = dir(r, s + 1);
      const glm::vec2 ua(float(s) / segments, float(r) / rings),
          ud(float(s + 1) / segments, float(r + 1) / rings);
      push(out, m, nm, a * 0.5f, a, c, ua);
      push(out, m, nm, b * 0.5f, b, c, {ua.x, ud.y});
      push(out, m, nm, d * 0.5f, d, c, ud);
      push(out, m, nm, a * 0.5f, a, c, ua);
      push(out, m, nm, d * 0.5f, d, c, ud);
      push(out, m, nm, e * 0.5f, e, c, {ud.x, ua.y});
    }
  }
}

GpuBatch::GpuBatch() {
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  const GLsizei stride = sizeof(Vertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, color)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, uv)));
  glBindVertexArray(0);
}

GpuBatch::~GpuBatch() {
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void GpuBatch::upload(const std::vector<Vertex>& vertices, Primitive primitive) {
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
               vertices.data(), GL_STATIC_DRAW);
  count_ = vertices.size();
  primitive_ = primitive;
}

void GpuBatch::draw() const {
  if (count_ == 0) return;
  glBindVertexArray(vao_);
  const GLenum mode = primitive_ == Primitive::triangles ? GL_TRIANGLES
                      : primitive_ == Primitive::lines   ? GL_LINES
                                                         : GL_POINTS;
  glDrawArrays(mode, 0, static_cast<GLsizei>(count_));
  glBindVertexArray(0);
}

}  // namespace imc::render
