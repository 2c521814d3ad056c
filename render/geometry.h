// CPU-side triangle geometry for everything that is not the mesh (floor, shelves, tool
// models, info screen, test bars) and a GPU batch that draws it. The vertex layout
// (location 0 position, 1 normal, 2 colour, 3 uv) is the one every program reads.
// GpuBatch owns its GL buffers and needs its context current. Not on the replicated path.
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace imc::render {

struct Vertex {
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f, 1.0f, 0.0f};
  glm::vec4 color{1.0f};
  glm::vec2 uv{0.0f};
};

using Triangles = std::vector<Vertex>;  // three vertices per triangle, ccw seen from outside

// Builders append to `out`, transformed by `m` (normals by its inverse transpose).
void add_quad(Triangles& out, glm::vec3 origin, glm::vec3 edge_u, glm::vec3 edge_v, glm::vec4 color,
              glm::vec2 uv_scale = glm::vec2(1.0f));
void add_box(Triangles& out, const glm::mat4& m, glm::vec4 color);  // unit cube [-0.5, 0.5]^3
void add_cylinder(Triangles& out, const glm::mat4& m, glm::vec4 color,
                  int segments = 24);  // r 0.5, y in [-0.5, 0.5]
void add_sphere(Triangles& out, const glm::mat4& m, glm::vec4 color, int rings = 12,
                int segments = 24);  // r 0.5

// Lines for debug drawing and markers: two vertices per segment.
using Lines = std::vector<Vertex>;

enum class Primitive { triangles, lines, points };

class GpuBatch {
 public:
  GpuBatch();
  ~GpuBatch();
  GpuBatch(const GpuBatch&) = delete;
  GpuBatch& operator=(const GpuBatch&) = delete;

  void upload(const std::vector<Vertex>& vertices, Primitive primitive);
  void draw() const;
  std::size_t vertex_count() const { return count_; }

 private:
  unsigned vao_ = 0, vbo_ = 0;
  std::size_t count_ = 0;
  Primitive primitive_ = Primitive::triangles;
};

}  // namespace imc::render
