// What OBJ and PLY import/export share: the plain intermediate MeshData the parsers
// produce and the writers consume, and build_mesh, which turns it into a valid Mesh
// (merging coinciding vertices, repairing or rejecting non-manifold input, scaling to
// the standard size, detecting sharp edges by dihedral angle). Plain values, no
// threads. Deterministic (same bytes -> same Mesh), but file IO is not on the
// replicated path: the master imports and ships the resulting state.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/ids.h"
#include "mesh/mesh.h"

namespace imc::mesh {

// A mesh as files describe it. Attribute arrays are empty or hold one entry per
// position. Triangles index positions, 3 per triangle, counter-clockwise.
struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // read for completeness; Mesh derives its own
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec4> colors;  // RGBA in [0,1]
  std::vector<std::uint32_t> triangles;
  // Where each triangle / position came from, for messages: a 1-based line number
  // when sources_are_lines (OBJ, ASCII PLY), else the 0-based face / vertex index of
  // the file (binary PLY).
  std::vector<std::uint32_t> triangle_sources;
  std::vector<std::uint32_t> vertex_sources;
  bool sources_are_lines = true;
  std::uint32_t index_base = 0;       // how the file numbers vertices in messages: OBJ 1, PLY 0
  std::vector<std::string> warnings;  // tolerated oddities found while parsing

  [[nodiscard]] std::size_t triangle_count() const { return triangles.size() / 3; }
};

// The default radius imported meshes are scaled to (metres): the same size as the
// default sphere primitive (scripts/run: --radius 0.3).
inline constexpr float kStandardRadius = 0.3f;

struct ImportOptions {
  // Positions whose distance is <= merge_distance (file units) become one vertex;
  // 0 merges only equal positions. The lowest-index vertex of a group survives.
  float merge_distance = 0.0f;
  // > 0: translate the bounding-box centre to the origin and scale uniformly so the
  // farthest vertex lies at this distance. 0 keeps the file's coordinates.
  float target_radius = kStandardRadius;
  // Interior edges whose faces' normals differ by more than this are marked sharp.
  float sharp_angle_deg = 40.0f;
  // true: repair non-manifold input (see docs/mesh_files.md) and list each repair in
  // the warnings; false: reject it with an error naming the first problem.
  bool repair = true;
  TessellationParams params{};
};

struct ImportReport {
  std::vector<std::string> warnings;  // parser warnings followed by repairs
  std::uint32_t merged_vertices = 0;  // positions folded into an earlier one
  std::uint32_t dropped_faces = 0;
  std::uint32_t flipped_faces = 0;
  std::uint32_t split_vertices = 0;    // non-manifold vertices duplicated per fan
  std::uint32_t removed_vertices = 0;  // not used by any face
  std::uint32_t sharp_edges = 0;
  double scale = 1.0;      // applied after centring
  glm::dvec3 centre{0.0};  // subtracted before scaling (file units)
};

struct Imported {
  Mesh mesh;
  ImportReport report;
};

// `name` prefixes every message ("cube.obj:12: ..."). Never returns a half-built mesh.
base::Result<Imported> build_mesh(const MeshData& data, std::string_view name,
                                  const ImportOptions& options);

// Sharp-edge detection by dihedral angle over the whole mesh: sets the flag on both
// half-edges of every interior edge whose face normals differ by more than
// angle_deg, clears it elsewhere; returns the number of sharp edges.
std::uint32_t detect_sharp_edges(Mesh& mesh, float angle_deg);

// The live part of a mesh as MeshData (vertices in id order, compacted; faces in id
// order). Colours are omitted when all are Mesh::kDefaultColor, uvs when all zero.
MeshData mesh_to_data(const Mesh& mesh);

// ---- files (by extension: .obj, .ply) --------------------------------------------
enum class FileFormat { obj, ply_ascii, ply_binary };

// Reads and parses a whole file; messages are prefixed with `path` as given.
base::Result<MeshData> read_mesh_data(const std::string& path);
base::Result<Imported> import_mesh_file(const std::string& path, const ImportOptions& options);
// The format for a path's extension: .obj -> obj, .ply -> ply_binary.
base::Result<FileFormat> format_for_path(const std::string& path);
// Writes `data` (or the mesh) in `format`; returns the number of bytes written.
base::Result<std::size_t> write_mesh_data(const MeshData& data, const std::string& path,
                                          FileFormat format);
base::Result<std::size_t> write_mesh_file(const Mesh& mesh, const std::string& path,
                                          FileFormat format);

}  // namespace imc::mesh
