// Closest points on a fixed copy of a triangle surface (the input of a global remesh,
// mesh/remesh.h), through a uniform grid of the triangles' bounding boxes.
// A query rates the triangles of the cells that the ball through its best candidate
// overlaps, so the answer is exact: the nearest point over all triangles, ties to the
// lower triangle index (independent of the grid). A hint (the triangle a previous
// query found) makes that ball tiny when points move little, as in relaxation.
// IEEE double arithmetic and sqrt only; single-threaded. Not replicated state.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/mesh.h"

namespace imc::mesh {

class SurfaceProjector {
 public:
  static constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;

  // Copies the live faces of `mesh` (positions as they are now).
  explicit SurfaceProjector(const Mesh& mesh);

  struct Hit {
    glm::dvec3 point{0.0};
    double dist2 = std::numeric_limits<double>::infinity();
    std::uint32_t triangle = kNoTriangle;  // index into the copy; kNoTriangle: empty surface
  };
  // The closest surface point to p. `hint`: a triangle index to try first (or
  // kNoTriangle); it changes only the cost, never the answer.
  [[nodiscard]] Hit closest(glm::dvec3 p, std::uint32_t hint = kNoTriangle) const;

  [[nodiscard]] std::size_t triangle_count() const { return tris_.size(); }
  // Corners of triangle i of the copy (face order of the input).
  [[nodiscard]] std::array<glm::dvec3, 3> triangle(std::uint32_t i) const {
    return {tris_[i].a, tris_[i].b, tris_[i].c};
  }

 private:
  struct Tri {
    glm::dvec3 a, b, c;
  };
  [[nodiscard]] glm::ivec3 cell_of(glm::dvec3 p) const;  // clamped to the grid
  [[nodiscard]] std::size_t index(glm::ivec3 c) const {
    return (static_cast<std::size_t>(c.z) * static_cast<std::size_t>(dims_.y) +
            static_cast<std::size_t>(c.y)) *
               static_cast<std::size_t>(dims_.x) +
           static_cast<std::size_t>(c.x);
  }
  void rate_cell(std::size_t cell, glm::dvec3 p, Hit& best) const;
  void rate(std::uint32_t t, glm::dvec3 p, Hit& best) const;

  std::vector<Tri> tris_;
  glm::dvec3 lo_{0.0};
  double inv_cell_ = 1.0;
  double cell2_ = 0.0;  // squared cell size
  glm::ivec3 dims_{0};
  std::vector<std::uint32_t> start_;  // CSR: cell -> [start_[c], start_[c + 1]) in items_
  std::vector<std::uint32_t> items_;  // triangle indices, ascending per cell
};

// The closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision
// Detection 5.1.5), in double.
glm::dvec3 closest_on_triangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c);

// How far the live vertices of `mesh` are from `surface` (for reports and tests).
struct SurfaceDistance {
  double max = 0.0;
  double mean = 0.0;
  std::size_t vertices = 0;
};
SurfaceDistance distance_to_surface(const Mesh& mesh, const SurfaceProjector& surface);

}  // namespace imc::mesh
