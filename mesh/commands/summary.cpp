#include "mesh/commands/summary.h"

#include <cstdio>

#include "mesh/state_hash.h"
#include "mesh/validate.h"

namespace imc::mesh::commands {

std::uint32_t edge_count(const Mesh& m) {
  std::uint32_t border = 0;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    if (!m.is_deleted(HalfEdgeId(i)) && m.is_border(HalfEdgeId(i))) ++border;
  }
  return (m.halfedge_count() + border) / 2;
}

std::uint32_t sharp_edge_count(const Mesh& m) {
  std::uint32_t n = 0;
  for (std::uint32_t i = 0; i < m.halfedge_slots(); ++i) {
    const HalfEdgeId h(i);
    if (m.is_deleted(h) || !m.is_sharp(h)) continue;
    const HalfEdgeId mate = m.mate(h);
    if (!mate.is_valid() || h.idx < mate.idx) ++n;
  }
  return n;
}

std::string hash_text(std::uint64_t hash) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

bool describe(const Mesh& m, Report& r) {
  r.add("vertices", m.vertex_count());
  r.add("faces", m.face_count());
  r.add("edges", edge_count(m));
  r.add("border_loops", m.border_loops().size());
  r.add("sharp_edges", sharp_edge_count(m));
  const ValidationReport v = validate(m);
  r.add_text("validate", v.ok() ? "ok" : std::to_string(v.total) + " violations");
  r.add_text("hash", hash_text(full_state_hash(m)));
  if (!v.ok()) r.add_list("violation", v.violations);
  return v.ok();
}

void describe_import(const ImportReport& rep, Report& r) {
  r.add("merged_vertices", rep.merged_vertices);
  r.add("dropped_faces", rep.dropped_faces);
  r.add("flipped_faces", rep.flipped_faces);
  r.add("split_vertices", rep.split_vertices);
  r.add("removed_vertices", rep.removed_vertices);
  char scale[32];
  std::snprintf(scale, sizeof scale, "%.9g", rep.scale);
  r.add_raw("scale", scale);
  r.add_list("warning", rep.warnings);
}

}  // namespace imc::mesh::commands
