// validate(mesh): checks every structural invariant of a Mesh and lists violations in
// readable text ("half-edge 12: next(prev) is 40, expected 12"). Pure function of the
// mesh, O(elements), no allocation beyond the report. Used by tests, importers and
// `imc-mesh validate`; not needed on the replicated path.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace imc::mesh {

struct ValidateOptions {
  bool allow_isolated_vertices = true;  // live vertices without any face
  std::size_t max_messages = 50;        // the report keeps this many texts; counts all
};

struct ValidationReport {
  std::vector<std::string> violations;  // the first max_messages, in check order
  std::size_t total = 0;                // all violations found
  [[nodiscard]] bool ok() const { return total == 0; }
  // One violation per line, plus "... and N more" when truncated; "ok" when none.
  [[nodiscard]] std::string text() const;
};

ValidationReport validate(const Mesh& mesh, const ValidateOptions& options = {});

}  // namespace imc::mesh
