// The predefined shapes a session starts from (thesis §2.4.2: sphere, cube, cylinder,
// cone, pyramid) and the landscape plane (§2.4.3), built at the mesh's preferred edge
// length L so the dynamic tessellation has little to do. Pure functions of their
// arguments (only + - * / sqrt and base/det_math), so every instance builds the same
// bits: on the replicated path. Vertex and face ids follow a documented generation
// order (see primitives.cpp); sharp edges are flagged where the shape has creases.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/glm.hpp>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

enum class Shape : std::uint8_t { sphere, cube, cylinder, cone, pyramid, landscape };
inline constexpr Shape kAllShapes[] = {Shape::sphere, Shape::cube,    Shape::cylinder,
                                       Shape::cone,   Shape::pyramid, Shape::landscape};

// "sphere", "cube", "cylinder", "cone", "pyramid", "landscape".
[[nodiscard]] std::string_view shape_name(Shape shape);
// Inverse of shape_name (exact, lower case); nullopt for anything else.
[[nodiscard]] std::optional<Shape> shape_from_name(std::string_view name);

// Refuses to build more faces than this (bad input must not allocate without bound).
inline constexpr std::uint32_t kMaxPrimitiveFaces = 4u << 20;

// `size_m` is the shape's radius r; every shape fits the box centre +- r:
//   sphere    radius r (a class-I geodesic icosphere of frequency n, n chosen so the
//             mean edge is closest to L);
//   cube      side 2r, its 12 edges sharp;
//   cylinder  radius r, height 2r (axis y), both rims sharp;
//   cone      base radius r, height 2r (apex up, +y), base rim sharp;
//   pyramid   square base 2r x 2r, apex 2r above it, its 8 edges sharp;
//   landscape the plane make_landscape(2r, 2r, ...).
// All but the landscape are closed 2-manifolds; the solids' base (where they have one)
// lies at centre.y - r. Errors (non-finite or non-positive size or L, more than
// kMaxPrimitiveFaces faces) name the argument: "primitive cube: size_m must be > 0,
// got -1". The mesh's TessellationParams are `params`.
[[nodiscard]] base::Result<Mesh> make_primitive(Shape shape, float size_m, glm::vec3 centre,
                                                const TessellationParams& params);

// A flat rectangular grid in the y = centre.y plane (normal +y), width along x and
// depth along z, with a border all round: squares of side close to 0.87 L, each cut
// by the same diagonal (valence 6 inside), so the sides and diagonals both lie in
// [0.8 L, 4/3 L]. uv = (x, z) in metres relative to the corner at minimum x and z,
// for the repeating detail texture.
[[nodiscard]] base::Result<Mesh> make_landscape(float width_m, float depth_m, glm::vec3 centre,
                                                const TessellationParams& params);

}  // namespace imc::mesh
