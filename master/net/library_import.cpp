#include "master/net/library_import.h"

#include <string_view>

#include "base/det_math.h"
#include "mesh/import.h"
#include "mesh/io_obj.h"
#include "mesh/io_ply.h"
#include "mesh/ply_meta.h"
#include "mesh/remesh.h"
#include "mesh/surface_projector.h"

namespace imc::master::net {

namespace {

// Over the file's triangles, in its own units (each interior edge counted twice).
double mean_edge_length(const mesh::MeshData& d) {
  double sum = 0.0;
  const std::size_t n = d.triangles.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t a = d.triangles[i];
    const std::uint32_t b = d.triangles[i % 3 == 2 ? i - 2 : i + 1];
    if (a >= d.positions.size() || b >= d.positions.size()) continue;
    const glm::dvec3 e = glm::dvec3(d.positions[a]) - glm::dvec3(d.positions[b]);
    sum += base::det::sqrt(glm::dot(e, e));
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

bool has_object_comments(std::string_view text) {
  const std::string_view head = text.substr(0, text.find("end_header"));
  return head.find("\ncomment IMC object ") != std::string_view::npos;
}

}  // namespace

bool is_imc_save(std::span<const std::uint8_t> bytes) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()),
                              std::min<std::size_t>(bytes.size(), 512));
  const std::size_t end = text.find("end_header");
  return text.rfind("ply\n", 0) == 0 &&
         text.substr(0, end).find("\ncomment IMC mesh\n") != std::string_view::npos;
}

base::Result<PreparedMesh> prepare_library_mesh(const SavedMesh& file, float edge_length_m,
                                                std::uint32_t iterations) {
  const std::string_view text(reinterpret_cast<const char*>(file.bytes.data()), file.bytes.size());
  base::Result<mesh::MeshData> data = file.format == protocol::MeshFormat::obj
                                          ? mesh::parse_obj(text, file.name)
                                          : mesh::parse_ply(text, file.name);
  if (!data) return std::move(data).error();
  const double file_edge = mean_edge_length(data.value());
  if (file.format == protocol::MeshFormat::ply && has_object_comments(text)) {
    // An IMC object (mesh/ply_meta.h) loads as it was saved, at its own tessellation
    // (issue 14 item 3): kept byte for byte once its comments read.
    if (auto meta = mesh::read_imc_ply(text, file.name); !meta) return std::move(meta).error();
    PreparedMesh same;
    same.mesh = file;
    same.mean_edge_m = file_edge;
    return same;
  }
  const double l = edge_length_m;
  if (is_imc_save(file.bytes) && file_edge >= 0.75 * l && file_edge <= 1.33 * l) {
    PreparedMesh same;
    same.mesh = file;
    same.mean_edge_m = file_edge;
    return same;  // an IMC save at this quality: LOAD_MESH gets exactly what was saved
  }
  mesh::ImportOptions options;  // as LOAD_MESH's apply builds it (replica/scene_modelling)
  options.params.edge_length = edge_length_m;
  auto imported = mesh::build_mesh(data.value(), file.name, options);
  if (!imported) return std::move(imported).error();
  mesh::Mesh& m = imported.value().mesh;
  PreparedMesh out;
  out.mesh = file;
  out.faces_in = static_cast<std::uint32_t>(data.value().triangle_count());
  out.sharp_edges = imported.value().report.sharp_edges;
  out.mean_edge_m = file_edge;
  const mesh::SurfaceProjector input(m);
  mesh::RemeshOptions ro;
  ro.surface = &input;
  (void)mesh::remesh(m, edge_length_m, iterations, ro);
  const std::string ply = mesh::write_ply(mesh::mesh_to_data(m));
  out.mesh.format = protocol::MeshFormat::ply;
  out.mesh.bytes.assign(ply.begin(), ply.end());
  out.retessellated = true;
  out.faces_out = m.face_count();
  return out;
}

}  // namespace imc::master::net
