// What imc-mesh reports of a mesh: counts, topology, validation and the state hash,
// and of an import: what the repair did. Pure functions of the mesh; not on the
// replicated path.
#pragma once

#include <cstdint>
#include <string>

#include "mesh/commands/report.h"
#include "mesh/import.h"
#include "mesh/mesh.h"

namespace imc::mesh::commands {

// Edges: (live half-edges + border half-edges) / 2, each edge counted once.
[[nodiscard]] std::uint32_t edge_count(const Mesh& m);
// Sharp edges, each counted once (a border half-edge alone, an inner pair once).
[[nodiscard]] std::uint32_t sharp_edge_count(const Mesh& m);
// The state hash as imc-mesh prints it: 16 lower-case hex digits, no "0x".
[[nodiscard]] std::string hash_text(std::uint64_t hash);

// vertices, faces, edges, border_loops, sharp_edges, validate ("ok" or "N violations"),
// hash, and each violation; true when the mesh is valid.
bool describe(const Mesh& m, Report& r);
// merged/dropped/flipped/split/removed counts, the scale, each warning.
void describe_import(const ImportReport& rep, Report& r);

}  // namespace imc::mesh::commands
