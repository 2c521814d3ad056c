// Corner normals: each vertex's fan is walked ccw from halfedge(v) (the border edge on
// a border vertex, else the first sharp outgoing edge, else halfedge(v)), and cut into
// wedges where an outgoing edge is sharp. Face normals are summed area-weighted in
// double in fan order, so the result is a fixed function of the mesh.
#include "mesh/normals.h"

#include <algorithm>
#include <vector>

#include "base/det_math.h"

namespace imc::mesh {

glm::vec3 face_area_normal(const Mesh& mesh, FaceId f) {
  const auto t = mesh.face_vertices(f);
  const glm::vec3 a = mesh.position(t[0]);
  return glm::cross(mesh.position(t[1]) - a, mesh.position(t[2]) - a);
}

glm::vec3 face_normal(const Mesh& mesh, FaceId f) {
  const glm::vec3 n = face_area_normal(mesh, f);
  const float len2 = glm::dot(n, n);
  return len2 > 0.0f ? n / std::sqrt(len2) : glm::vec3(0.0f);
}

bool normals_exceed_dihedral(glm::vec3 a, glm::vec3 b, float cos_limit) {
  if (a == glm::vec3(0.0f) || b == glm::vec3(0.0f)) return false;
  return glm::dot(a, b) < cos_limit;
}

bool exceeds_dihedral(const Mesh& mesh, HalfEdgeId h, float cos_limit) {
  if (mesh.is_border(h)) return false;
  return normals_exceed_dihedral(face_normal(mesh, mesh.face(h)),
                                 face_normal(mesh, mesh.face(mesh.mate(h))), cos_limit);
}

std::uint32_t mark_sharp_edges_around(Mesh& mesh, std::span<const VertexId> vertices,
                                      float angle_deg) {
  // base::det::sin/cos: base/det_math.h's own polynomials, bit-identical on every
  // compiler and OS (DESIGN.md §4), not libm.
  const float cos_limit =
      base::det::cos(static_cast<float>(static_cast<double>(angle_deg) * (base::det::kPi / 180.0)));
  std::vector<HalfEdgeId> edges;  // one half-edge per edge, the smaller id
  for (VertexId v : vertices) {
    if (!mesh.is_live(v)) continue;
    mesh.for_each_outgoing(v, [&](HalfEdgeId h) {
      const HalfEdgeId m = mesh.mate(h);
      edges.push_back(m.is_valid() && m < h ? m : h);
      // The fan's last edge (border vertex) is incoming only; prev(h) reaches it.
      const HalfEdgeId in = mesh.prev(h);
      if (mesh.is_border(in)) edges.push_back(in);
    });
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::uint32_t sharp = 0;
  for (HalfEdgeId h : edges) {
    const bool s = exceeds_dihedral(mesh, h, cos_limit);
    if (mesh.is_sharp(h) != s) mesh.set_sharp(h, s);
    sharp += s;
  }
  return sharp;
}

void update_vertex_normals(Mesh& mesh, VertexId v) {
  if (!mesh.is_live(v) || mesh.is_isolated(v)) return;
  // Fan in ccw order, rotated to start at a wedge boundary.
  std::vector<HalfEdgeId> fan;
  mesh.for_each_outgoing(v, [&](HalfEdgeId h) { fan.push_back(h); });
  if (!mesh.is_border(fan.front())) {
    const auto first_sharp =
        std::find_if(fan.begin(), fan.end(), [&](HalfEdgeId h) { return mesh.is_sharp(h); });
    if (first_sharp != fan.end()) std::rotate(fan.begin(), first_sharp, fan.end());
  }
  std::size_t begin = 0;
  while (begin < fan.size()) {
    std::size_t end = begin + 1;
    while (end < fan.size() && !mesh.is_sharp(fan[end])) ++end;
    glm::dvec3 sum(0.0);
    for (std::size_t i = begin; i < end; ++i)
      sum += glm::dvec3(face_area_normal(mesh, mesh.face(fan[i])));
    const double len2 = glm::dot(sum, sum);
    const glm::vec3 n = len2 > 0.0 ? glm::vec3(sum / std::sqrt(len2)) : glm::vec3(0.0f);
    for (std::size_t i = begin; i < end; ++i) mesh.set_normal(fan[i], n);
    begin = end;
  }
}

void compute_normals(Mesh& mesh) {
  for (std::uint32_t v = 0; v < mesh.vertex_slots(); ++v) update_vertex_normals(mesh, VertexId(v));
}

std::uint32_t update_normals(Mesh& mesh, ChangeCursor& cursor) {
  const Changes changes = mesh.changes_since(cursor);
  if (changes.everything) {
    compute_normals(mesh);
    return mesh.vertex_count();
  }
  std::vector<VertexId> seeds(changes.vertices.begin(), changes.vertices.end());
  for (FaceId f : changes.faces)
    if (mesh.is_live(f))
      for (VertexId v : mesh.face_vertices(f)) seeds.push_back(v);
  std::vector<VertexId> todo;
  for (VertexId v : seeds) {
    if (!mesh.is_live(v)) continue;
    todo.push_back(v);
    mesh.for_each_neighbor(v, [&](VertexId n) { todo.push_back(n); });
  }
  std::sort(todo.begin(), todo.end());
  todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
  for (VertexId v : todo) update_vertex_normals(mesh, v);
  return static_cast<std::uint32_t>(todo.size());
}

}  // namespace imc::mesh
