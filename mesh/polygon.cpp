#include "mesh/polygon.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace imc::mesh {

namespace {

using P2 = glm::dvec2;

double cross2(P2 o, P2 a, P2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Closed segments [a, b] and [c, d] share a point.
bool segments_touch(P2 a, P2 b, P2 c, P2 d) {
  const double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a),
               d4 = cross2(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](P2 p, P2 q, P2 r) {  // r on segment pq, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  return (d1 == 0 && on(a, b, c)) || (d2 == 0 && on(a, b, d)) || (d3 == 0 && on(c, d, a)) ||
         (d4 == 0 && on(c, d, b));
}

base::Error cannot(std::string why) {
  return base::Error{base::ErrorKind::bad_value, {}, {}, std::move(why)};
}

}  // namespace

base::Status triangulate_polygon(const std::vector<glm::vec3>& positions,
                                 std::vector<std::uint32_t> idx, std::vector<std::uint32_t>& out) {
  // A corner repeated next to itself ("f 1 2 2 3") is dropped.
  std::vector<std::uint32_t> poly;
  poly.reserve(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k)
    if (idx[k] != idx[(k + 1) % idx.size()]) poly.push_back(idx[k]);
  const std::size_t n = poly.size();
  if (n < 3) return cannot("degenerate (fewer than 3 distinct corners)");
  if (n == 3) {
    out.insert(out.end(), poly.begin(), poly.end());
    return base::Ok{};
  }
  glm::dvec3 normal(0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const glm::dvec3 a(positions[poly[k]]), b(positions[poly[(k + 1) % n]]);
    normal +=
        glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const glm::dvec3 an = glm::abs(normal);
  const int drop = an.x >= an.y && an.x >= an.z ? 0 : an.y >= an.z ? 1 : 2;
  if (!(an[drop] > 0.0)) return cannot("degenerate (zero area)");
  // A polygon that is not flat (e.g. a scanner's warped quad) has no plane to clip it
  // in: the fan from its first corner, as before ear clipping. Flat: every corner
  // within 1e-3 of the polygon's size from the plane through the centroid.
  {
    const glm::dvec3 unit = normal / std::sqrt(glm::dot(normal, normal));
    glm::dvec3 centroid(0.0), lo(positions[poly[0]]), hi(positions[poly[0]]);
    for (std::size_t k = 0; k < n; ++k) {
      const glm::dvec3 p(positions[poly[k]]);
      centroid += p;
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    centroid /= static_cast<double>(n);
    const double size = glm::length(hi - lo);
    double off = 0.0;
    for (std::size_t k = 0; k < n; ++k)
      off = std::max(off, std::abs(glm::dot(glm::dvec3(positions[poly[k]]) - centroid, unit)));
    if (off > 1e-3 * size) {
      for (std::size_t k = 1; k + 1 < n; ++k)
        out.insert(out.end(), {poly[0], poly[k], poly[k + 1]});
      return base::Ok{};
    }
  }
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;  // (u, v, drop) right-handed
  const double flip = normal[drop] > 0.0 ? 1.0 : -1.0;
  std::vector<P2> q(n);
  for (std::size_t k = 0; k < n; ++k) {
    const glm::dvec3 p(positions[poly[k]]);
    q[k] = P2(p[u], flip * p[v]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t j = k + 1; j < n; ++j) {
      if (poly[k] == poly[j] || q[k] == q[j]) {
        return cannot("self-intersecting (corners " + std::to_string(k + 1) + " and " +
                      std::to_string(j + 1) + " coincide)");
      }
    }
  }
  // Edges k = (k, k+1): adjacent ones may only share their common corner, others nothing.
  for (std::size_t k = 0; k < n; ++k) {
    const P2 a = q[k], b = q[(k + 1) % n];
    for (std::size_t j = k + 1; j < n; ++j) {
      const P2 c = q[j], d = q[(j + 1) % n];
      bool bad = false;
      if (j == k + 1 || (k == 0 && j == n - 1)) {
        // Adjacent: folding back onto each other (a spike) is the only way to overlap.
        const P2 s = j == k + 1 ? b : a;  // shared corner
        const P2 x = j == k + 1 ? a : b, y = j == k + 1 ? d : c;
        bad = cross2(s, x, y) == 0.0 && glm::dot(x - s, y - s) > 0.0;
      } else {
        bad = segments_touch(a, b, c, d);
      }
      if (bad) {
        return cannot("self-intersecting (edges " + std::to_string(k + 1) + "-" +
                      std::to_string((k + 1) % n + 1) + " and " + std::to_string(j + 1) + "-" +
                      std::to_string((j + 1) % n + 1) + " meet)");
      }
    }
  }
  std::vector<std::size_t> rest(n);
  for (std::size_t k = 0; k < n; ++k) rest[k] = k;
  std::size_t i = 1, misses = 0;
  while (rest.size() > 3) {
    const std::size_t m = rest.size();
    if (i >= m) i = 0;
    const std::size_t pa = rest[(i + m - 1) % m], pb = rest[i], pc = rest[(i + 1) % m];
    bool ear = cross2(q[pa], q[pb], q[pc]) > 0.0;
    for (std::size_t k = 0; ear && k < m; ++k) {
      const std::size_t r = rest[k];
      if (r == pa || r == pb || r == pc) continue;
      ear = !(cross2(q[pa], q[pb], q[r]) >= 0.0 && cross2(q[pb], q[pc], q[r]) >= 0.0 &&
              cross2(q[pc], q[pa], q[r]) >= 0.0);
    }
    if (!ear) {
      if (++misses > m) return cannot("no ear left (collinear corners?)");
      ++i;
      continue;
    }
    misses = 0;
    out.insert(out.end(), {poly[pa], poly[pb], poly[pc]});
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
  }
  if (!(cross2(q[rest[0]], q[rest[1]], q[rest[2]]) > 0.0)) {
    return cannot("no ear left (collinear corners?)");
  }
  out.insert(out.end(), {poly[rest[0]], poly[rest[1]], poly[rest[2]]});
  return base::Ok{};
}

}  // namespace imc::mesh
