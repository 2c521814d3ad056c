// Mesh building and ACTION handling of Scene::apply (see scene_modelling.h).
#include "replica/scene_modelling.h"

#include <cmath>
#include <string>
#include <string_view>

#include "mesh/import.h"
#include "mesh/io_obj.h"
#include "mesh/io_ply.h"
#include "mesh/modelling.h"
#include "mesh/pipe_edit.h"
#include "mesh/pipes.h"
#include "mesh/ply_meta.h"
#include "mesh/primitives.h"
#include "mesh/remesh.h"

namespace imc::replica {
namespace {

using protocol::Action;
using protocol::DragPhase;
using protocol::EditMode;
using protocol::ModellerKind;
using protocol::SculptDirection;

glm::vec3 to_glm(const protocol::Vec3& v) {
  return {v[0], v[1], v[2]};
}
glm::vec4 to_glm(const protocol::Rgba& v) {
  return {v[0], v[1], v[2], v[3]};
}

mesh::TessellationParams params_for(float edge_length_m) {
  mesh::TessellationParams p;
  if (std::isfinite(edge_length_m) && edge_length_m > 0) p.edge_length = edge_length_m;
  return p;
}

// The tessellation clean-up after a sculpt step (mesh/remesh). It reports no
// VertexEvents, so a drag, whose selection outlives the command, uses the event-
// reporting drag_step_cleanup() per step and this full clean-up once when it ends.
mesh::LocalTessellation cleanup() {
  return [](mesh::Mesh& m, std::span<const mesh::VertexId> region,
            std::vector<mesh::VertexEvent>&) { (void)mesh::tessellate(m, region); };
}

base::Result<mesh::Mesh> import_bytes(const CreationRecord& rec,
                                      const mesh::TessellationParams& params) {
  const std::string name = rec.mesh_name.empty() ? "imported mesh" : rec.mesh_name;
  if (rec.mesh_bytes.empty()) {
    return base::Error{
        base::ErrorKind::invalid_argument,
        name,
        {},
        "no mesh bytes inline (bundled references are not shipped with every instance)"};
  }
  if (rec.mesh_format == protocol::MeshFormat::none)
    return base::Error{base::ErrorKind::invalid_argument, name, {}, "mesh_format is none"};
  const std::string_view text(reinterpret_cast<const char*>(rec.mesh_bytes.data()),
                              rec.mesh_bytes.size());
  base::Result<mesh::MeshData> data = rec.mesh_format == protocol::MeshFormat::obj
                                          ? mesh::parse_obj(text, name)
                                          : mesh::parse_ply(text, name);
  if (!data) return data.error();
  mesh::ImportOptions options;
  options.params = params;
  auto imported = mesh::build_mesh(data.value(), name, options);
  if (!imported) return imported.error();
  return std::move(imported.value().mesh);
}

// A unit quaternion (w, x, y, z) applied to v: v + 2 w (q x v) + 2 q x (q x v), with q the
// vector part; double, + - * only (docs/architecture.md §4).
glm::dvec3 rotate(const glm::vec4& wxyz, const glm::dvec3& v) {
  const glm::dvec3 q(wxyz[1], wxyz[2], wxyz[3]);
  const double w = wxyz[0];
  const glm::dvec3 c(q.y * v.z - q.z * v.y, q.z * v.x - q.x * v.z, q.x * v.y - q.y * v.x);
  const glm::dvec3 d(q.y * c.z - q.z * c.y, q.z * c.x - q.x * c.z, q.x * c.y - q.y * c.x);
  return v + 2.0 * (w * c + d);
}

// ply_room: the file's transform (p_room = position + rotation * (scale * p)) applied to
// the positions, the pipe centrelines, ring frames and radii.
void bake_transform(const mesh::ObjectTransform& t, mesh::MeshData& data, mesh::PipeSet& pipes) {
  const auto place = [&](glm::vec3 p) {
    return glm::vec3(glm::dvec3(t.position_m) +
                     rotate(t.rotation_wxyz, static_cast<double>(t.scale) * glm::dvec3(p)));
  };
  for (glm::vec3& p : data.positions) p = place(p);
  data.normals.clear();  // the Mesh derives its own
  for (mesh::Pipe& pipe : pipes.pipes) {
    for (glm::vec3& c : pipe.centreline) c = place(c);
    pipe.front.frame_x = glm::vec3(rotate(t.rotation_wxyz, glm::dvec3(pipe.front.frame_x)));
    pipe.back.frame_x = glm::vec3(rotate(t.rotation_wxyz, glm::dvec3(pipe.back.frame_x)));
    pipe.radius_m *= t.scale;
  }
}

protocol::ModellerKind modeller_of(mesh::ObjectKind k) {
  switch (k) {
    case mesh::ObjectKind::landscape:
      return protocol::ModellerKind::landscape;
    case mesh::ObjectKind::pipes:
      return protocol::ModellerKind::pipes;
    case mesh::ObjectKind::blob:
    case mesh::ObjectKind::imported:
      break;
  }
  return protocol::ModellerKind::blob;
}

// LOAD_MESH ply_object / ply_room (docs/mesh_files.md §3.1): the file's coordinates and
// exact colours as they are (no centring, no rescaling), its modeller kind, and for pipes
// the skeleton, whose ring ids are the file's vertex indices. A plain PLY (no IMC
// comments) loads as an imported blob in its own coordinates. Sharp edges are re-detected
// on blobs and imports only (landscapes and pipes have none).
base::Result<ModellerBuild> build_saved(const CreationRecord& rec,
                                        const mesh::TessellationParams& params) {
  const std::string name = rec.mesh_name.empty() ? "saved mesh" : rec.mesh_name;
  const std::string_view text(reinterpret_cast<const char*>(rec.mesh_bytes.data()),
                              rec.mesh_bytes.size());
  auto file = mesh::read_imc_ply(text, name);
  if (!file) return file.error();
  mesh::ImcPly& f = file.value();
  mesh::ImcObjectMeta meta = f.meta.value_or(mesh::ImcObjectMeta{});
  if (rec.mesh_format == protocol::MeshFormat::ply_room)
    bake_transform(meta.transform, f.data, meta.pipes);
  const bool pipes = meta.kind == mesh::ObjectKind::pipes;
  const bool smooth = pipes || meta.kind == mesh::ObjectKind::landscape;
  mesh::ImportOptions options;
  options.params = params;
  options.target_radius = 0.0f;
  options.repair = !pipes;  // the skeleton names the file's vertices as they are
  if (smooth) options.sharp_angle_deg = 180.0f;
  auto imported = mesh::build_mesh(f.data, name, options);
  if (!imported) return imported.error();
  const mesh::ImportReport& report = imported.value().report;
  if (pipes && (report.merged_vertices != 0 || report.removed_vertices != 0)) {
    return base::Error{base::ErrorKind::bad_value,
                       name,
                       {},
                       "pipe skeleton",
                       "the file's vertices as they are",
                       std::to_string(report.merged_vertices) + " merged, " +
                           std::to_string(report.removed_vertices) + " unused"};
  }
  ModellerBuild out{std::move(imported.value().mesh), modeller_of(meta.kind),
                    meta.kind == mesh::ObjectKind::imported ? protocol::BlobShape::imported
                                                            : protocol::BlobShape::none,
                    std::move(meta.pipes)};
  return out;
}

}  // namespace

void set_quality(mesh::Mesh& mesh, float edge_length_m) {
  mesh::TessellationParams p = mesh.params();
  if (std::isfinite(edge_length_m) && edge_length_m > 0) p.edge_length = edge_length_m;
  mesh.set_params(p);
}

namespace {

base::Result<mesh::Mesh> build_record_mesh(const CreationRecord& rec, float edge_length_m) {
  const mesh::TessellationParams params = params_for(edge_length_m);
  const glm::vec3 centre = to_glm(rec.centre);
  switch (rec.kind) {
    case ModellerKind::pipes: {
      mesh::Mesh m;
      m.set_params(params);
      return m;
    }
    case ModellerKind::landscape: {
      const float half = rec.size_m > 0 ? rec.size_m : kDefaultLandscapeHalfExtentM;
      auto land = mesh::make_landscape(2 * half, 2 * half, centre, params);
      if (!land) return land;
      // Plain grass (thesis Fig 4.7): a landscape's vertex colours are material weights
      // (r sand, g grass, b rock, a snow; room/palette.h).
      mesh::Mesh& m = land.value();
      for (std::uint32_t i = 0; i < m.vertex_slots(); ++i)
        if (!m.is_deleted(mesh::VertexId(i)))
          m.set_color(mesh::VertexId(i), kLandscapeStartWeights);
      return land;
    }
    case ModellerKind::blob:
      break;
  }
  const float r = rec.size_m > 0 ? rec.size_m : kDefaultBlobRadiusM;
  switch (rec.shape) {
    case protocol::BlobShape::sphere:
      return mesh::make_primitive(mesh::Shape::sphere, r, centre, params);
    case protocol::BlobShape::cube:
      return mesh::make_primitive(mesh::Shape::cube, r, centre, params);
    case protocol::BlobShape::cylinder:
      return mesh::make_primitive(mesh::Shape::cylinder, r, centre, params);
    case protocol::BlobShape::cone:
      return mesh::make_primitive(mesh::Shape::cone, r, centre, params);
    case protocol::BlobShape::pyramid:
      return mesh::make_primitive(mesh::Shape::pyramid, r, centre, params);
    case protocol::BlobShape::imported:
      return import_bytes(rec, params);
    case protocol::BlobShape::none:
      break;
  }
  return base::Error{base::ErrorKind::invalid_argument, "blob modeller", {}, "shape none"};
}

}  // namespace

base::Result<ModellerBuild> build_modeller(const CreationRecord& rec, float edge_length_m) {
  if (loads_as_saved(rec.mesh_format)) return build_saved(rec, params_for(edge_length_m));
  auto built = build_record_mesh(rec, edge_length_m);
  if (!built) return built.error();
  return ModellerBuild{std::move(built.value()), rec.kind, rec.shape, {}};
}

void end_drag(ModellerState& state) {
  state.drag.has_selection = false;
  state.drag.selection = mesh::DragSelection{};
}

void finish_drag(mesh::Mesh& mesh, ModellerState& state) {
  if (state.drag.has_selection) {
    std::vector<mesh::VertexId> region;
    for (mesh::VertexId v : state.drag.selection.vertices) {
      if (mesh.is_live(v)) region.push_back(v);
    }
    (void)mesh::tessellate(mesh, region);
  }
  end_drag(state);
}

namespace {

// The displacement a drag applies: along `direction` only when constrained.
glm::vec3 drag_vector(const DragState& d, const Action& a) {
  const glm::vec3 disp = to_glm(a.drag_displacement);
  if (!d.constrained) return disp;
  glm::vec3 dir = to_glm(d.direction);
  const float len = glm::length(dir);
  if (!(len > 0) || !std::isfinite(len)) return glm::vec3(0.0f);
  dir = dir / len;
  return dir * glm::dot(disp, dir);
}

void drag(mesh::Mesh& mesh, ModellerState& state, ModellerKind kind, const Action& a) {
  DragState& d = state.drag;
  if (a.phase == DragPhase::begin) {
    end_drag(state);
    if (a.vertex_id == protocol::kNoVertex) return;
    const float radius = d.falloff_m > 0 ? d.falloff_m : a.radius;
    const auto metric = kind == ModellerKind::landscape ? mesh::DistanceMetric::horizontal
                                                        : mesh::DistanceMetric::euclidean;
    auto sel = mesh::select_for_drag(mesh, mesh::VertexId(a.vertex_id), radius, metric);
    if (!sel) return;
    d.selection = std::move(sel.value());
    d.has_selection = true;
    d.dragging = true;
    return;
  }
  if (!d.has_selection) return;
  (void)mesh::drag_to(mesh, d.selection, drag_vector(d, a), mesh::drag_step_cleanup());
  if (a.phase == DragPhase::end) {
    finish_drag(mesh, state);
    d.dragging = false;
  }
}

void sculpt(mesh::Mesh& mesh, ModellerKind kind, const Action& a) {
  if (a.vertex_id == protocol::kNoVertex) return;
  const float amount = a.sculpt == SculptDirection::outward ? a.strength : -a.strength;
  const mesh::VertexId v(a.vertex_id);
  if (kind == ModellerKind::landscape) {
    (void)mesh::raise_landscape(mesh, v, a.radius, amount, cleanup());
  } else {
    (void)mesh::sculpt(mesh, v, a.radius, amount, cleanup());
  }
}

void pipes(mesh::Mesh& mesh, ModellerState& state, const Action& a) {
  PipeState& p = state.pipes;
  const glm::vec3 point = to_glm(a.position);
  if (a.phase == DragPhase::begin) {
    auto end = mesh::begin_stroke(p.set, point, a.radius, to_glm(state.color), p.params);
    p.drawing = end.ok();
    if (end) p.active = end.value();
    return;
  }
  if (!p.drawing) return;
  (void)mesh::extend_pipe(p.set, mesh, p.active, point, p.params);
  if (a.phase == DragPhase::end) p.drawing = false;
}

}  // namespace

void apply_action(mesh::Mesh& mesh, ModellerState& state, ModellerKind kind, const Action& a) {
  if (a.sculpt != SculptDirection::none) {
    if (kind != ModellerKind::pipes) sculpt(mesh, kind, a);
    return;
  }
  // Paint: phase none, or begin / move of a paint stroke (the master marks a press's
  // first ACTION begin, so it opens an edit) while no drag or pipe stroke is active.
  if (state.edit_mode == EditMode::paint && a.phase != DragPhase::end &&
      (a.phase == DragPhase::none || (!state.drag.has_selection && !state.pipes.drawing))) {
    if (a.vertex_id != protocol::kNoVertex) {
      (void)mesh::paint(mesh, mesh::VertexId(a.vertex_id), a.radius, to_glm(a.color), a.strength);
    }
    return;
  }
  if (a.phase == DragPhase::none) return;
  if (kind == ModellerKind::pipes) {
    pipes(mesh, state, a);
  } else {
    drag(mesh, state, kind, a);
  }
}

base::Status apply_pipe_edit(mesh::Mesh& mesh, ModellerState& state, ModellerKind kind,
                             const protocol::PipeEdit& e) {
  if (kind != ModellerKind::pipes)
    return base::Error{base::ErrorKind::invalid_argument,
                       "PIPE_EDIT",
                       {},
                       "the active modeller is not the pipe modeller"};
  PipeState& p = state.pipes;
  p.drawing = false;
  switch (e.op) {
    case protocol::PipeEditOp::remove:
      return mesh::delete_pipe(p.set, mesh, e.pipe_id);
    case protocol::PipeEditOp::cut: {
      auto cut = mesh::cut_pipe(p.set, mesh, e.pipe_id, e.first);
      if (!cut) return std::move(cut).error();
      return base::Ok{};
    }
    case protocol::PipeEditOp::shorten:
      return mesh::shorten_pipe(p.set, mesh, e.pipe_id,
                                e.from_front ? mesh::PipeSide::front : mesh::PipeSide::back,
                                e.first);
    case protocol::PipeEditOp::radius:
      return mesh::set_pipe_radius(p.set, mesh, e.pipe_id, e.first, e.last, e.radius_m);
  }
  return base::Ok{};
}

}  // namespace imc::replica
