// Keeps the GPU copy of an imc::mesh::Mesh current: three corners per face slot,
// refreshed from the mesh's change journal. Only faces near what changed are
// re-read, only the attributes that really differ are sent, and only their corner
// ranges (a colour-only edit sends colour bytes only). Owns the CPU mirror, not the
// mesh; the buffers need their GL context current. Not on the replicated path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesh/mesh.h"
#include "render/surface_buffers.h"

namespace imc::render {

struct SyncStats {
  bool rebuilt = false;           // everything re-read and re-sent
  std::size_t faces_checked = 0;  // face slots re-read from the mesh
  std::size_t faces_changed = 0;  // of those, with some attribute different
};

class MeshSurface {
 public:
  // Call after the mesh's normals are up to date (mesh/normals update_normals); a
  // corner without a normal (a mesh whose normals nobody maintains, like the replicated
  // Scene's) gets the normal mesh/normals would give it, computed from its wedge.
  SyncStats sync(const mesh::Mesh& mesh, SurfaceBuffers& buffers);
  // Forget the state: the next sync rebuilds (a new mesh, a new GL context).
  void reset();
  const SurfaceArrays& arrays() const { return arrays_; }
  std::size_t capacity_faces() const { return arrays_.corners() / 3; }

 private:
  SyncStats rebuild(const mesh::Mesh& mesh, SurfaceBuffers& buffers);
  void mark_face(mesh::FaceId f);
  void mark_around(const mesh::Mesh& mesh, mesh::VertexId v);

  mesh::ChangeCursor cursor_;
  SurfaceArrays arrays_;
  bool initialised_ = false;
  // Dirty-face bookkeeping, reused between syncs (epoch stamps, no clearing).
  std::vector<std::uint32_t> face_stamp_;
  std::vector<std::uint32_t> vertex_stamp_;
  std::uint32_t epoch_ = 0;
  std::vector<std::uint32_t> dirty_faces_;
};

// Writes the three corners of face slot f into `arrays` at 3f (degenerate when the
// slot is deleted). Returns the SurfaceAttribute bits that changed.
std::uint8_t write_face(const mesh::Mesh& mesh, mesh::FaceId f, SurfaceArrays& arrays);

}  // namespace imc::render
