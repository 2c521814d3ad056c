#include "render/mesh_surface.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh/normals.h"

namespace imc::render {

namespace {

// The normal mesh/normals would store for corner h (update_vertex_normals): the
// normalised area-weighted sum over h's wedge, the fan around origin(h) between sharp
// edges (or the border). For meshes whose corner normals are not maintained (the
// replicated Scene's), so the view is smooth with sharp edges kept without writing to
// the mesh. Same fan order and summation, so the result equals the stored normal.
glm::vec3 wedge_normal(const mesh::Mesh& m, mesh::HalfEdgeId h) {
  thread_local std::vector<mesh::HalfEdgeId> fan;  // scratch; render is single-threaded per context
  fan.clear();
  m.for_each_outgoing(m.origin(h), [&](mesh::HalfEdgeId e) { fan.push_back(e); });
  const std::size_t n = fan.size();
  if (n == 0) return glm::vec3(0.0f);
  std::size_t rot = 0;
  if (!m.is_border(fan.front())) {
    for (std::size_t i = 0; i < n; ++i) {
      if (m.is_sharp(fan[i])) {
        rot = i;
        break;
      }
    }
  }
  auto at = [&](std::size_t j) { return fan[(rot + j) % n]; };
  std::size_t pos = n;
  for (std::size_t j = 0; j < n; ++j) {
    if (at(j) == h) {
      pos = j;
      break;
    }
  }
  if (pos == n) return glm::vec3(0.0f);
  std::size_t begin = pos;
  while (begin > 0 && !m.is_sharp(at(begin))) --begin;
  std::size_t end = pos + 1;
  while (end < n && !m.is_sharp(at(end))) ++end;
  glm::dvec3 sum(0.0);
  for (std::size_t j = begin; j < end; ++j)
    sum += glm::dvec3(mesh::face_area_normal(m, m.face(at(j))));
  const double len2 = glm::dot(sum, sum);
  return len2 > 0.0 ? glm::vec3(sum / std::sqrt(len2)) : glm::vec3(0.0f);
}

}  // namespace

std::uint8_t write_face(const mesh::Mesh& m, mesh::FaceId f, SurfaceArrays& a) {
  const std::size_t base = std::size_t(f.value()) * 3;
  glm::vec3 pos[3], nrm[3];
  glm::vec4 col[3];
  glm::vec2 uv[3];
  if (!m.is_live(f)) {
    for (int k = 0; k < 3; ++k) {
      pos[k] = glm::vec3(0.0f);
      nrm[k] = glm::vec3(0.0f, 1.0f, 0.0f);
      col[k] = glm::vec4(0.0f);
      uv[k] = glm::vec2(0.0f);
    }
  } else {
    const auto hs = m.face_halfedges(f);
    for (int k = 0; k < 3; ++k) {
      const mesh::VertexId v = m.origin(hs[k]);
      pos[k] = m.position(v);
      col[k] = m.color(v);
      uv[k] = m.uv(v);
    }
    const glm::vec3 fn = glm::cross(pos[1] - pos[0], pos[2] - pos[0]);
    const float fl = glm::length(fn);
    for (int k = 0; k < 3; ++k) {
      glm::vec3 n = m.normal(hs[k]);
      if (!(glm::dot(n, n) > 1e-20f)) n = wedge_normal(m, hs[k]);
      nrm[k] = glm::dot(n, n) > 1e-20f ? n : (fl > 0.0f ? fn / fl : glm::vec3(0.0f, 1.0f, 0.0f));
    }
  }
  std::uint8_t changed = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = base + std::size_t(k);
    if (a.positions[i] != pos[k])
      changed |= std::uint8_t(SurfaceAttribute::position), a.positions[i] = pos[k];
    if (a.normals[i] != nrm[k])
      changed |= std::uint8_t(SurfaceAttribute::normal), a.normals[i] = nrm[k];
    if (a.colors[i] != col[k])
      changed |= std::uint8_t(SurfaceAttribute::color), a.colors[i] = col[k];
    if (a.uvs[i] != uv[k]) changed |= std::uint8_t(SurfaceAttribute::uv), a.uvs[i] = uv[k];
  }
  return changed;
}

void MeshSurface::reset() {
  initialised_ = false;
  cursor_ = {};
}

SyncStats MeshSurface::rebuild(const mesh::Mesh& m, SurfaceBuffers& buffers) {
  SyncStats s;
  s.rebuilt = true;
  // Room to grow: tessellation adds faces while sculpting, and growing past the
  // capacity costs a full rebuild.
  const std::size_t capacity = std::size_t(m.face_slots()) + std::size_t(m.face_slots()) / 4 + 1024;
  arrays_ = SurfaceArrays();
  arrays_.resize(capacity * 3);
  for (std::uint32_t f = 0; f < capacity; ++f) {
    if (f < m.face_slots())
      write_face(m, mesh::FaceId(f), arrays_);
    else
      for (int k = 0; k < 3; ++k)
        arrays_.colors[std::size_t(f) * 3 + std::size_t(k)] = glm::vec4(0.0f);
  }
  s.faces_checked = m.face_slots();
  s.faces_changed = m.face_slots();
  buffers.upload_all(arrays_);
  initialised_ = true;
  return s;
}

void MeshSurface::mark_face(mesh::FaceId f) {
  if (!f.is_valid()) return;
  if (f.value() >= face_stamp_.size()) face_stamp_.resize(std::size_t(f.value()) + 1, 0);
  if (face_stamp_[f.value()] == epoch_) return;
  face_stamp_[f.value()] = epoch_;
  dirty_faces_.push_back(f.value());
}

// The faces whose corners may have changed when v changed: v's own faces and those of
// its neighbours (their corner normals average v's faces).
void MeshSurface::mark_around(const mesh::Mesh& m, mesh::VertexId v) {
  if (!m.is_live(v)) return;
  auto visit = [&](mesh::VertexId u) {
    if (u.value() >= vertex_stamp_.size()) vertex_stamp_.resize(std::size_t(u.value()) + 1, 0);
    if (vertex_stamp_[u.value()] == epoch_) return;
    vertex_stamp_[u.value()] = epoch_;
    m.for_each_outgoing(u, [&](mesh::HalfEdgeId h) { mark_face(m.face(h)); });
  };
  visit(v);
  m.for_each_neighbor(v, visit);
}

SyncStats MeshSurface::sync(const mesh::Mesh& m, SurfaceBuffers& buffers) {
  const mesh::Changes changes = m.changes_since(cursor_);
  if (!initialised_ || changes.everything || m.face_slots() > capacity_faces() ||
      buffers.corners() != arrays_.corners()) {
    return rebuild(m, buffers);
  }
  if (++epoch_ == 0) {  // stamps wrapped: start clean
    std::fill(face_stamp_.begin(), face_stamp_.end(), 0);
    std::fill(vertex_stamp_.begin(), vertex_stamp_.end(), 0);
    epoch_ = 1;
  }
  dirty_faces_.clear();
  for (mesh::VertexId v : changes.vertices) mark_around(m, v);
  for (mesh::FaceId f : changes.faces) {
    mark_face(f);
    if (m.is_live(f)) {
      for (mesh::VertexId v : m.face_vertices(f)) mark_around(m, v);
    }
  }
  SyncStats s;
  std::vector<std::uint32_t> per_attribute[4];
  for (std::uint32_t f : dirty_faces_) {
    if (f >= m.face_slots()) continue;
    ++s.faces_checked;
    const std::uint8_t changed = write_face(m, mesh::FaceId(f), arrays_);
    if (changed == 0) continue;
    ++s.faces_changed;
    for (int bit = 0; bit < 4; ++bit) {
      if (changed & (1u << bit)) per_attribute[bit].push_back(f);
    }
  }
  for (int bit = 0; bit < 4; ++bit) {
    if (per_attribute[bit].empty()) continue;
    const std::vector<CornerRange> ranges = face_ranges(std::move(per_attribute[bit]));
    buffers.update(arrays_, std::uint8_t(1u << bit), ranges);
  }
  return s;
}

}  // namespace imc::render
