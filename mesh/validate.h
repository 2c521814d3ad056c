// validate(mesh): checks every structural invariant of a Mesh and lists violations in
// readable text ("half-edge 12: next(prev) is 40, expected 12"). The one structure
// check: validate_records runs the same checks on raw record arrays with every index
// bounds-checked, so deserialize can hand it the arrays it decoded from untrusted
// bytes before they become a Mesh. Pure functions, O(elements), no allocation beyond
// the report and one counter per vertex. Used by tests, importers, `imc-mesh
// validate` and deserialize; no need for them on the replicated path otherwise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace imc::mesh {

struct ValidateOptions {
  bool allow_isolated_vertices = true;  // live vertices without any face
  std::size_t max_messages = 50;        // the report keeps this many texts; counts all
  bool stop_at_first = false;           // stop at the first violation (total is then 1)
};

struct ValidationReport {
  std::vector<std::string> violations;  // the first max_messages, in check order
  std::size_t total = 0;                // all violations found
  [[nodiscard]] bool ok() const { return total == 0; }
  // One violation per line, plus "... and N more" when truncated; "ok" when none.
  [[nodiscard]] std::string text() const;
};

// The state of a mesh as arrays: a Mesh's own (validate) or any decoded ones. Ids in
// the arrays may be anything; the check never reads outside them.
struct MeshRecords {
  std::span<const Mesh::VertexRec> vertices;
  std::span<const Mesh::HalfEdgeRec> halfedges;
  std::span<const Mesh::FaceRec> faces;
  std::span<const VertexId> free_vertices;
  std::span<const HalfEdgeId> free_halfedges;
  std::span<const FaceId> free_faces;
  // The sharp half-edge count the mesh keeps, checked against the flags when given
  // (decoded arrays have none: Mesh::assign counts them).
  std::optional<std::uint32_t> sharp_halfedges;
};

ValidationReport validate(const Mesh& mesh, const ValidateOptions& options = {});
ValidationReport validate_records(const MeshRecords& records, const ValidateOptions& options = {});

}  // namespace imc::mesh
