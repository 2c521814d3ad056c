// A library mesh made ready for the session before it is offered as a load slot (issue
// 14 item 4): a mesh from elsewhere (a scan, a .ply/.obj put into the library by hand)
// is re-tessellated to the session's quality edge length on the master, once, and the
// slot holds the result as a binary PLY, so every replica's LOAD_MESH apply is the plain
// parse and build it always was. An IMC save already at the session's quality stays
// byte for byte what was saved, and so does every IMC object file. The re-tessellation runs here,
// off the replicated path: its output bytes are an input of the session (recorded as the capture's
// library_mesh event), so a replay on any build uses the bytes and never re-runs it.
// Single-threaded.
#pragma once

#include <cstdint>
#include <span>

#include "base/error.h"
#include "master/master_core.h"

namespace imc::master::net {

struct PreparedMesh {
  SavedMesh mesh;              // name and format of the file; bytes: what LOAD_MESH sends
  bool retessellated = false;  // false: the file's own bytes
  std::uint32_t faces_in = 0;  // the file's triangles (0 when left as it is)
  std::uint32_t faces_out = 0;
  std::uint32_t sharp_edges = 0;  // detected on the import (kept by the remesher)
  double mean_edge_m = 0.0;       // the file's mean edge length, in its own units
};

// The first lines of a PLY that IMC wrote ("comment IMC mesh" in its header).
[[nodiscard]] bool is_imc_save(std::span<const std::uint8_t> bytes);

// An IMC object file (`comment IMC object`, mesh/ply_meta.h) is left as it is, once its
// comments read: it loads as it was saved. An older IMC save whose mean edge length (in
// the file's units: IMC saves are in room metres) lies in [0.75 L, 1.33 L] too. Anything else is
// built as LOAD_MESH builds it (centred, farthest vertex at mesh::kStandardRadius, sharp edges by
// ImportOptions' dihedral angle), remeshed (mesh/remesh.h, `iterations` rounds, projected onto the
// input; colours interpolated, sharp edges split but kept) to L = edge_length_m and
// written as binary PLY. Errors: the file's parse or build error.
[[nodiscard]] base::Result<PreparedMesh> prepare_library_mesh(const SavedMesh& file,
                                                              float edge_length_m,
                                                              std::uint32_t iterations = 3);

}  // namespace imc::master::net
