// The mesh-building and mesh-editing parts of Scene::apply: the initial mesh of a
// modeller (primitives, landscape plane, imported file bytes) and ACTION for each
// modeller and edit mode (drag, sculpt, landscape, paint, pipes), each followed by the
// local tessellation clean-up inside the same command. Internal to replica/; on the
// replicated path (pure functions of their arguments, single-threaded).
#pragma once

#include "base/error.h"
#include "mesh/mesh.h"
#include "mesh/pipes.h"
#include "protocol/command.h"
#include "replica/scene_state.h"

namespace imc::replica {

// Default sizes when CREATE's size_m is 0 (metres).
inline constexpr float kDefaultBlobRadiusM = 0.3f;
inline constexpr float kDefaultLandscapeHalfExtentM = 1.2f;
// The start landscape's vertex colour: the weights of plain grass (thesis Fig 4.7).
inline constexpr glm::vec4 kLandscapeStartWeights{0.0f, 1.0f, 0.0f, 0.0f};
// SET_QUALITY is clamped to this range (a non-finite value is ignored).
inline constexpr float kMinEdgeLengthM = 0.002f;
inline constexpr float kMaxEdgeLengthM = 1.0f;

// What a creation record builds: the mesh, and the modeller it belongs to. For CREATE,
// RESET and plain LOAD_MESH that is the record's own kind and shape; an object loaded as
// saved (MeshFormat ply_object / ply_room) takes its kind from the file, and a pipe set
// its skeleton.
struct ModellerBuild {
  mesh::Mesh mesh;
  protocol::ModellerKind kind = protocol::ModellerKind::blob;
  protocol::BlobShape shape = protocol::BlobShape::none;
  mesh::PipeSet pipes;
};

// The modeller `rec` describes at the preferred edge length; the error names the shape
// or the file and what was wrong (e.g. "cube.ply:3: ...").
[[nodiscard]] base::Result<ModellerBuild> build_modeller(const CreationRecord& rec,
                                                         float edge_length_m);
// MeshFormat ply_object and ply_room: a file IMC saved, as it was saved.
[[nodiscard]] constexpr bool loads_as_saved(protocol::MeshFormat f) {
  return f == protocol::MeshFormat::ply_object || f == protocol::MeshFormat::ply_room;
}
// Sets the preferred edge length L (other tessellation parameters keep their defaults).
void set_quality(mesh::Mesh& mesh, float edge_length_m);
// Forgets the current drag selection (the mesh keeps where the drag left it).
void end_drag(ModellerState& state);
// Ends a drag: the tessellation clean-up over the selection, then end_drag.
void finish_drag(mesh::Mesh& mesh, ModellerState& state);
// One PIPE_EDIT (mesh/pipe_edit.h) on the pipe modeller: ends a stroke being drawn
// (refused or not), then the edit; the error (the mesh and pipes unchanged) when the
// modeller is not the pipe one or the edit is refused.
base::Status apply_pipe_edit(mesh::Mesh& mesh, ModellerState& state, protocol::ModellerKind kind,
                             const protocol::PipeEdit& e);
// One ACTION on the current modeller.
void apply_action(mesh::Mesh& mesh, ModellerState& state, protocol::ModellerKind kind,
                  const protocol::Action& action);

}  // namespace imc::replica
