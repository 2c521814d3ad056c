// Picking: the nearest vertex to a point, the "spotlight" vertex of the wand (thesis
// §3.5.7: distance to the wand combined with distance to the pointing ray), and
// ray-triangle intersection with the interpolated surface point. Runs on the master
// (input handling); the picked ids travel inside commands. Deterministic (ties go to
// the lower id) and single-threaded; the grid is the caller's.
#pragma once

#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/ids.h"
#include "mesh/mesh.h"
#include "mesh/spatial_grid.h"

namespace imc::mesh {

// A cone from the wand along its pointing direction. A vertex qualifies when it lies
// within max_distance of the wand and its distance to the pointing ray (a half-line;
// behind the wand: the distance to the wand) is at most near_radius + tan(half angle)
// * its distance along the ray. Qualifying vertices are rated
//   rating = |p - origin| + ray_weight * distance_to_ray(p)
// and the smallest rating wins: near the wand a vertex must lie almost on the ray,
// far away the distance to the wand dominates, and with ray_weight 1 a clearly nearer
// vertex beats one exactly on the ray (thesis figure 3.14, "vertex 1").
struct Spotlight {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // normalised internally; zero: no ray
  float max_distance = 1.0f;               // metres
  float cone_half_angle_deg = 15.0f;
  float near_radius = 0.05f;  // metres: the cone's radius at the wand
  float ray_weight = 1.0f;    // >= 0
};

struct VertexPick {
  VertexId vertex;  // invalid when nothing qualified
  double rating = std::numeric_limits<double>::infinity();
};

// The rating above as a function object (shared by the grid search and the brute
// force reference); +inf for points outside the spotlight.
class SpotlightRating {
 public:
  explicit SpotlightRating(const Spotlight& s);
  double operator()(glm::vec3 p) const;
  // Lower bound of the rating over the box [lo, hi], +inf when no point of it qualifies.
  double box_bound(glm::dvec3 lo, glm::dvec3 hi) const;
  [[nodiscard]] glm::dvec3 origin() const { return o_; }
  [[nodiscard]] double max_distance() const { return max_; }
  [[nodiscard]] bool has_direction() const { return has_dir_; }
  [[nodiscard]] glm::dvec3 direction() const { return dir_; }  // unit

 private:
  double ray_distance(glm::dvec3 d, double& t) const;
  glm::dvec3 o_;
  glm::dvec3 dir_;
  bool has_dir_;
  double max_;
  double slope_;
  double near_;
  double weight_;
};

VertexPick pick_spotlight(const SpatialGrid& grid, const Spotlight& spotlight);
// Nearest vertex to p within max_distance (Euclidean; rating = distance).
VertexPick nearest_vertex(const SpatialGrid& grid, glm::vec3 p,
                          float max_distance = std::numeric_limits<float>::infinity());

// Reference implementations over every live vertex (tests and benchmarks).
VertexPick pick_spotlight_brute(const Mesh& mesh, const Spotlight& spotlight);
VertexPick nearest_vertex_brute(const Mesh& mesh, glm::vec3 p,
                                float max_distance = std::numeric_limits<float>::infinity());

// Ray against triangle (a, b, c), both sides (Moller-Trumbore in double). On a hit
// (t >= 0) fills t and the barycentric (u, v) of the point a + u (b - a) + v (c - a).
bool intersect_triangle(glm::dvec3 origin, glm::dvec3 direction, glm::dvec3 a, glm::dvec3 b,
                        glm::dvec3 c, double& t, double& u, double& v);

struct RayHit {
  FaceId face;                                         // invalid: no hit
  double t = std::numeric_limits<double>::infinity();  // in units of |direction|
  double u = 0.0;
  double v = 0.0;
  glm::vec3 position{0.0f};  // the interpolated surface point
};

// First face the ray meets within max_t (ties: lower face id). O(faces).
RayHit raycast(const Mesh& mesh, glm::vec3 origin, glm::vec3 direction,
               double max_t = std::numeric_limits<double>::infinity());
// Faces bucketed by the grid cells their bounding boxes overlap, so a ray tests only
// the faces of the cells it passes (3D DDA), nearest cells first, stopping once the
// next cell starts beyond the best hit. Same result as raycast() (tests compare).
// Faces spanning more than kMaxCells cells are kept aside and tested on every ray.
// Updated incrementally from the change journal like SpatialGrid.
class FaceGrid {
 public:
  static constexpr std::uint32_t kMaxCells = 64;

  explicit FaceGrid(float cell_size);
  [[nodiscard]] float cell_size() const { return cell_; }
  [[nodiscard]] std::size_t size() const { return count_; }
  void clear();
  // (Re-)inserts live face f with its current corner positions.
  void insert(const Mesh& mesh, FaceId f);
  void remove(FaceId f);
  void rebuild(const Mesh& mesh);
  // Changed faces are re-inserted or removed; the faces around moved vertices re-inserted.
  void update(const Mesh& mesh, ChangeCursor& cursor);
  [[nodiscard]] RayHit raycast(const Mesh& mesh, glm::vec3 origin, glm::vec3 direction,
                               double max_t = std::numeric_limits<double>::infinity()) const;

 private:
  struct Range {
    glm::ivec3 lo{0}, hi{-1};
    bool present = false;
    bool large = false;
  };
  [[nodiscard]] static std::uint64_t key(glm::ivec3 c);
  std::vector<std::uint32_t>* bucket(glm::ivec3 c);
  [[nodiscard]] const std::vector<std::uint32_t>* bucket(glm::ivec3 c) const;

  float cell_;
  double inv_cell_;
  std::size_t count_ = 0;
  std::vector<Range> ranges_;  // by face id
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>>
      cells_;  // lookups only, never iterated (allowed: order-free; picking runs on the master
               // only)
  std::vector<std::uint32_t> large_;
  glm::ivec3 occupied_lo_{0}, occupied_hi_{-1};  // grows, never shrinks
};

// The point and the colour at barycentric (u, v) of face f (corners in face order).
glm::vec3 surface_point(const Mesh& mesh, FaceId f, double u, double v);
glm::vec4 surface_color(const Mesh& mesh, FaceId f, double u, double v);

}  // namespace imc::mesh
