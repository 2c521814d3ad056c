// Primitive construction. Two builders cover every shape:
//  - Lattice: flat triangles (corner ids of a small polyhedron) cut into n^2 similar
//    triangles. A lattice point is keyed by its integer barycentric weights over the
//    polyhedron's corners, so points on shared edges are merged exactly, and its
//    position is computed once from the key in double (optionally projected onto the
//    sphere). Vertex ids follow first appearance (faces in order, rows, columns);
//    an edge is sharp when both ends lie on one sharp polyhedron edge.
//  - Rings: circles of points at given heights joined by a zipper that advances on
//    whichever ring's next point has the smaller angle (ties: the first ring), used
//    for the cylinder, the cone and their caps.
// Only + - * / sqrt and base::det::sincos; no libm.
#include "mesh/primitives.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "base/det_math.h"

namespace imc::mesh {
namespace {

// A primitive's refusal of its arguments: "primitive cube: size_m must be finite and > 0".
base::Error bad_argument(const char* who, std::string why) {
  return base::Error{base::ErrorKind::invalid_argument, who, {}, std::move(why)};
}

std::string num(double x) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(x));
  return std::string(buf, r.ptr);
}

bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

// Lattice steps across a length: the step closest to `target` (at least one).
std::uint32_t steps_for(double length, double target) {
  const double n = std::floor(length / target + 0.5);
  return n < 1.0 ? 1u : static_cast<std::uint32_t>(n);
}

// ---- lattice builder --------------------------------------------------------------
using Key = std::array<std::uint32_t, 6>;  // (corner, weight) x 3, sorted by corner

struct Lattice {
  std::vector<glm::dvec3> corners;
  std::vector<std::array<std::uint32_t, 2>> sharp;  // polyhedron edges, (low, high)
  std::uint32_t n = 1;
  bool project = false;  // onto the sphere of `radius` about the origin
  double radius = 1.0;

  std::map<Key, std::uint32_t> index;
  std::vector<Key> keys;
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> triangles;

  std::uint32_t point(std::array<std::uint32_t, 3> c, std::array<std::uint32_t, 3> w) {
    std::array<std::pair<std::uint32_t, std::uint32_t>, 3> cw{
        {{c[0], w[0]}, {c[1], w[1]}, {c[2], w[2]}}};
    for (auto& e : cw)
      if (e.second == 0) e = {0xFFFFFFFFu, 0};
    std::sort(cw.begin(), cw.end());
    const Key key{cw[0].first, cw[0].second, cw[1].first, cw[1].second, cw[2].first, cw[2].second};
    auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(positions.size()));
    if (!inserted) return it->second;
    glm::dvec3 q(0.0);
    for (const auto& [corner, weight] : cw)
      if (weight != 0) q += static_cast<double>(weight) * corners[corner];
    q /= static_cast<double>(n);
    if (project) q *= radius / std::sqrt(glm::dot(q, q));
    keys.push_back(key);
    positions.emplace_back(q);
    return it->second;
  }

  // Triangle (a, b, c), ccw, cut into n^2: rows i from a, row i holds i + 1 points.
  void face(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    auto p = [&](std::uint32_t i, std::uint32_t j) { return point({a, b, c}, {n - i, i - j, j}); };
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = 0; j <= i; ++j) {
        triangles.insert(triangles.end(), {p(i, j), p(i + 1, j), p(i + 1, j + 1)});
        if (j < i) triangles.insert(triangles.end(), {p(i, j), p(i + 1, j + 1), p(i, j + 1)});
      }
  }

  // Both ends' corners together are exactly two corners forming a sharp edge.
  bool on_sharp_edge(std::uint32_t u, std::uint32_t v) const {
    std::uint32_t cs[2] = {0, 0};
    std::size_t k = 0;
    for (const Key* key : {&keys[u], &keys[v]})
      for (std::size_t e = 0; e < 6; e += 2) {
        const std::uint32_t c = (*key)[e];
        if (c == 0xFFFFFFFFu || (k > 0 && cs[0] == c) || (k > 1 && cs[1] == c)) continue;
        if (k == 2) return false;  // a third corner: inside a face
        cs[k++] = c;
      }
    if (k != 2) return false;
    const std::array<std::uint32_t, 2> edge{std::min(cs[0], cs[1]), std::max(cs[0], cs[1])};
    return std::find(sharp.begin(), sharp.end(), edge) != sharp.end();
  }
};

void mark_sharp(Mesh& m, const Lattice& lat) {
  if (lat.sharp.empty()) return;
  for (std::uint32_t h = 0; h < m.halfedge_slots(); ++h) {
    const HalfEdgeId he(h);
    if (!m.is_live(he) || m.is_border(he) || m.mate(he).idx < h) continue;
    if (lat.on_sharp_edge(m.origin(he).idx, m.target(he).idx)) m.set_sharp(he, true);
  }
}

// ---- ring builder -----------------------------------------------------------------
struct Ring {
  std::vector<std::uint32_t> ids;
  double offset = 0.0;  // angular offset in steps (0 or 0.5)
  [[nodiscard]] double turn(std::size_t i) const {
    return (static_cast<double>(i) + offset) / static_cast<double>(ids.size());
  }
};

struct RingMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> triangles;

  // Points at angle 2 pi (j + offset) / count from +x towards -z, at height y.
  Ring ring(std::uint32_t count, double radius, double y, double offset) {
    Ring r{std::vector<std::uint32_t>(count), offset};
    for (std::uint32_t j = 0; j < count; ++j) {
      r.ids[j] = static_cast<std::uint32_t>(positions.size());
      if (count == 1) {
        positions.emplace_back(0.0f, static_cast<float>(y), 0.0f);
        continue;
      }
      const auto sc = base::det::sincos(base::det::kTwoPi * r.turn(j));
      positions.emplace_back(glm::dvec3(radius * sc.cos, y, -radius * sc.sin));
    }
    return r;
  }
  // Joins ring a to ring b; outward normal = cross(ring direction, a -> b).
  void zip(const Ring& a, const Ring& b) {
    const std::size_t na = a.ids.size(), nb = b.ids.size();
    std::size_t i = 0, k = 0;
    auto id = [](const Ring& r, std::size_t i) { return r.ids[i % r.ids.size()]; };
    while (i < na || k < nb) {
      bool advance_a = nb == 1 || (k == nb) || (i < na && na > 1 && a.turn(i + 1) <= b.turn(k + 1));
      if (na == 1) advance_a = false;
      if (advance_a) {
        triangles.insert(triangles.end(), {id(a, i), id(a, i + 1), id(b, k)});
        ++i;
      } else {
        triangles.insert(triangles.end(), {id(a, i), id(b, k + 1), id(b, k)});
        ++k;
      }
      if (na == 1 && k == nb) break;
      if (nb == 1 && i == na) break;
    }
  }
};

// Disk from `rim` to a centre point at height y; `up` = outward normal +y.
void cap(RingMesh& rm, const Ring& rim, double radius, double y, double step, bool up) {
  const std::uint32_t rings = steps_for(radius, step);
  Ring outer = rim;
  const auto m = static_cast<double>(rim.ids.size());
  for (std::uint32_t t = rings; t-- > 0;) {
    const double f = static_cast<double>(t) / rings;
    const double count = std::floor(m * f + 0.5);
    const Ring inner = rm.ring(t == 0 ? 1u : static_cast<std::uint32_t>(std::max(3.0, count)),
                               radius * f, y, rim.offset);
    if (up)
      rm.zip(outer, inner);
    else
      rm.zip(inner, outer);
    outer = inner;
  }
}

void mark_ring_sharp(Mesh& m, const Ring& r) {
  for (std::size_t j = 0; j < r.ids.size(); ++j) {
    const HalfEdgeId h =
        m.find_halfedge(VertexId(r.ids[j]), VertexId(r.ids[(j + 1) % r.ids.size()]));
    if (h.is_valid()) m.set_sharp(h, true);
  }
}

base::Result<Mesh> finish(std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& tris,
                          glm::vec3 centre, const TessellationParams& params) {
  for (auto& p : positions) p += centre;
  auto m = Mesh::from_triangles(positions, tris, params);
  if (!m) return base::Error(m.error()).within("primitive");
  for (std::uint32_t v = 0; v < m->vertex_slots(); ++v) {  // box projection, metres
    const glm::vec3 d = positions[v] - centre;
    const glm::vec3 a = glm::abs(d);
    const glm::vec2 uv = a.x >= a.y && a.x >= a.z ? glm::vec2(d.z, d.y)
                         : a.y >= a.z             ? glm::vec2(d.x, d.z)
                                                  : glm::vec2(d.x, d.y);
    m->set_uv(VertexId(v), uv);
  }
  return m;
}

constexpr double kGridStep = 0.87;  // lattice step / L where sides and diagonals mix

base::Result<Mesh> lattice_shape(Lattice& lat,
                                 const std::vector<std::array<std::uint32_t, 3>>& faces,
                                 glm::vec3 centre, const TessellationParams& params) {
  for (const auto& f : faces) lat.face(f[0], f[1], f[2]);
  auto m = finish(lat.positions, lat.triangles, centre, params);
  if (m) mark_sharp(*m, lat);
  return m;
}

}  // namespace

std::string_view shape_name(Shape shape) {
  switch (shape) {
    case Shape::sphere:
      return "sphere";
    case Shape::cube:
      return "cube";
    case Shape::cylinder:
      return "cylinder";
    case Shape::cone:
      return "cone";
    case Shape::pyramid:
      return "pyramid";
    case Shape::landscape:
      return "landscape";
  }
  return "unknown";
}

std::optional<Shape> shape_from_name(std::string_view name) {
  for (Shape s : kAllShapes)
    if (shape_name(s) == name) return s;
  return std::nullopt;
}

base::Result<Mesh> make_primitive(Shape shape, float size_m, glm::vec3 centre,
                                  const TessellationParams& params) {
  const std::string who = "primitive " + std::string(shape_name(shape));
  const double r = size_m, L = params.edge_length;
  if (!positive(r))
    return bad_argument(who.c_str(), "size_m must be finite and > 0, got " + num(r));
  if (!positive(L))
    return bad_argument(who.c_str(), "edge_length must be finite and > 0, got " + num(L));
  if (!std::isfinite(centre.x) || !std::isfinite(centre.y) || !std::isfinite(centre.z))
    return bad_argument(who.c_str(), "centre must be finite");
  if (shape == Shape::landscape)
    return make_landscape(2.0f * size_m, 2.0f * size_m, centre, params);

  // Face estimate before any allocation (each shape's count is below this bound).
  const double per = std::max(1.0, std::floor(2.0 * r / (kGridStep * L) + 1.5));
  const double estimate = 24.0 * per * per + 64.0;
  if (estimate > kMaxPrimitiveFaces)
    return bad_argument(who.c_str(), "about " + num(estimate) + " faces exceed the limit of " +
                                         std::to_string(kMaxPrimitiveFaces) +
                                         " (raise edge_length)");

  Lattice lat;
  switch (shape) {
    case Shape::sphere: {
      const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
      const double s = 1.0 / std::sqrt(1.0 + phi * phi);
      for (const auto& c : std::vector<glm::dvec3>{{-1, phi, 0},
                                                   {1, phi, 0},
                                                   {-1, -phi, 0},
                                                   {1, -phi, 0},
                                                   {0, -1, phi},
                                                   {0, 1, phi},
                                                   {0, -1, -phi},
                                                   {0, 1, -phi},
                                                   {phi, 0, -1},
                                                   {phi, 0, 1},
                                                   {-phi, 0, -1},
                                                   {-phi, 0, 1}})
        lat.corners.push_back(c * s * r);
      // Icosahedron edge = 1.0515 r; projection lengthens lattice edges by ~1.12 on average.
      lat.n = steps_for(1.0515 * r * 1.12, L);
      lat.project = true;
      lat.radius = r;
      return lattice_shape(
          lat, {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}},
          centre, params);
    }
    case Shape::cube: {
      for (int i = 0; i < 8; ++i)
        lat.corners.emplace_back((i & 1) ? r : -r, (i & 2) ? r : -r, (i & 4) ? r : -r);
      lat.sharp = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                   {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
      lat.n = steps_for(2.0 * r, kGridStep * L);
      // Each side as two triangles (a, b, c), (a, c, d), ccw seen from outside.
      return lattice_shape(lat,
                           {{0, 2, 3},
                            {0, 3, 1},
                            {4, 5, 7},
                            {4, 7, 6},
                            {0, 1, 5},
                            {0, 5, 4},
                            {2, 6, 7},
                            {2, 7, 3},
                            {0, 4, 6},
                            {0, 6, 2},
                            {1, 3, 7},
                            {1, 7, 5}},
                           centre, params);
    }
    case Shape::pyramid: {
      lat.corners = {{-r, -r, -r}, {r, -r, -r}, {r, -r, r}, {-r, -r, r}, {0.0, r, 0.0}};
      lat.sharp = {{0, 1}, {1, 2}, {2, 3}, {0, 3}, {0, 4}, {1, 4}, {2, 4}, {3, 4}};
      lat.n = steps_for(2.0 * r, kGridStep * L);
      return lattice_shape(lat, {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}, {1, 4, 2}, {2, 4, 3}, {3, 4, 0}},
                           centre, params);
    }
    case Shape::cylinder:
    case Shape::cone: {
      RingMesh rm;
      const std::uint32_t m = std::max(3u, steps_for(base::det::kTwoPi * r, L));
      // base::det::sin: base/det_math.h's own, bit-identical everywhere (not libm).
      const double chord = 2.0 * r * base::det::sin(base::det::kPi / m);
      const double row = chord * 0.8660254037844386;  // equilateral row height
      const bool cone = shape == Shape::cone;
      const std::uint32_t rows = steps_for(cone ? std::sqrt(5.0) * r : 2.0 * r, row);
      const Ring base = rm.ring(m, r, -r, 0.0);
      Ring below = base, top;
      for (std::uint32_t t = 1; t <= rows; ++t) {
        const double f = static_cast<double>(t) / rows;
        const double off = (t % 2) ? 0.5 : 0.0;
        const double count = cone ? std::max(3.0, std::floor(m * (1.0 - f) + 0.5)) : m;
        const Ring above = rm.ring(cone && t == rows ? 1u : static_cast<std::uint32_t>(count),
                                   cone ? r * (1.0 - f) : r, -r + 2.0 * r * f, off);
        rm.zip(below, above);
        below = above;
      }
      top = below;
      cap(rm, base, r, -r, row, false);
      if (!cone) cap(rm, top, r, r, row, true);
      auto mesh = finish(rm.positions, rm.triangles, centre, params);
      if (mesh) {
        mark_ring_sharp(*mesh, base);
        if (!cone) mark_ring_sharp(*mesh, top);
      }
      return mesh;
    }
    case Shape::landscape:
      break;
  }
  return bad_argument(who.c_str(), "unknown shape");
}

base::Result<Mesh> make_landscape(float width_m, float depth_m, glm::vec3 centre,
                                  const TessellationParams& params) {
  const double w = width_m, d = depth_m, L = params.edge_length;
  if (!positive(w))
    return bad_argument("landscape", "width_m must be finite and > 0, got " + num(w));
  if (!positive(d))
    return bad_argument("landscape", "depth_m must be finite and > 0, got " + num(d));
  if (!positive(L))
    return bad_argument("landscape", "edge_length must be finite and > 0, got " + num(L));
  if (!std::isfinite(centre.x) || !std::isfinite(centre.y) || !std::isfinite(centre.z))
    return bad_argument("landscape", "centre must be finite");
  const double fx = std::floor(w / (kGridStep * L) + 0.5),
               fz = std::floor(d / (kGridStep * L) + 0.5);
  if (2.0 * std::max(fx, 1.0) * std::max(fz, 1.0) > kMaxPrimitiveFaces)
    return bad_argument("landscape", "about " + num(2.0 * fx * fz) + " faces exceed the limit of " +
                                         std::to_string(kMaxPrimitiveFaces) +
                                         " (raise edge_length)");
  const std::uint32_t nx = steps_for(w, kGridStep * L), nz = steps_for(d, kGridStep * L);
  std::vector<glm::vec3> p;
  std::vector<std::uint32_t> idx;
  for (std::uint32_t z = 0; z <= nz; ++z)
    for (std::uint32_t x = 0; x <= nx; ++x)
      p.emplace_back(glm::dvec3(-w / 2 + w * x / nx, 0.0, -d / 2 + d * z / nz));
  auto at = [nx](std::uint32_t x, std::uint32_t z) { return z * (nx + 1) + x; };
  for (std::uint32_t z = 0; z < nz; ++z)
    for (std::uint32_t x = 0; x < nx; ++x) {
      idx.insert(idx.end(), {at(x, z), at(x, z + 1), at(x + 1, z)});
      idx.insert(idx.end(), {at(x + 1, z), at(x, z + 1), at(x + 1, z + 1)});
    }
  std::vector<glm::vec2> uv;
  for (const auto& q : p)
    uv.emplace_back(static_cast<float>(q.x + w / 2), static_cast<float>(q.z + d / 2));
  for (auto& q : p) q += centre;
  auto m = Mesh::from_triangles(p, idx, params);
  if (!m) return base::Error(m.error()).within("landscape");
  for (std::uint32_t v = 0; v < m->vertex_slots(); ++v) m->set_uv(VertexId(v), uv[v]);
  return m;
}

}  // namespace imc::mesh
