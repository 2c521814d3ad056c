// The master's input-to-command logic (see master_core.h).
#include "master/master_core.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mesh/import.h"
#include "mesh/io_obj.h"
#include "mesh/io_ply.h"
#include "mesh/picking.h"
#include "mesh/ply_meta.h"
#include "mesh/simplify.h"
#include "protocol/snapshot_blob.h"
#include "replica/scene_objects.h"
#include "room/help_images.h"
#include "room/palette.h"

namespace imc::master {
namespace {

using protocol::Action;
using protocol::DragPhase;
using protocol::EditMode;
using protocol::ModellerKind;

// Where CREATE puts the shapes (room frame): within reach, between the shelves.
constexpr protocol::Vec3 kBlobCentre{0.0f, 1.1f, -0.3f};
constexpr protocol::Vec3 kLandscapeCentre{0.0f, 0.8f, -0.2f};
constexpr float kLandscapeHalfExtentM = 0.9f;
constexpr std::uint32_t kToolMessageMs = 3000;
constexpr float kDuplicateOffsetM = 0.35f;
constexpr protocol::Transform kLoadPlace{{0.55f, 1.2f, -0.9f}, {1, 0, 0, 0}, 1.0f};
constexpr double kObjectReachM = 4.0;  // the grab tool picks objects within this distance

constexpr std::uint8_t kButtonTrigger = 1, kButtonPullOut = 2, kButtonPushIn = 4;

DVec3 sub(const DVec3& a, const DVec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

DVec3 normalized(const DVec3& v) {
  const double len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (!(len2 > 0.0)) return {0.0, 0.0, 0.0};
  const double len = std::sqrt(len2);  // correctly rounded everywhere (DESIGN.md §4)
  return {v[0] / len, v[1] / len, v[2] / len};
}

// q * (0, v) * conj(q) for a unit quaternion (w, x, y, z): products and sums only.
DVec3 rotate(const DQuat& q, const DVec3& v) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const DVec3 u{x, y, z};
  const DVec3 t{2.0 * (u[1] * v[2] - u[2] * v[1]), 2.0 * (u[2] * v[0] - u[0] * v[2]),
                2.0 * (u[0] * v[1] - u[1] * v[0])};
  return {v[0] + w * t[0] + (u[1] * t[2] - u[2] * t[1]),
          v[1] + w * t[1] + (u[2] * t[0] - u[0] * t[2]),
          v[2] + w * t[2] + (u[0] * t[1] - u[1] * t[0])};
}

protocol::Vec3 to_vec3(const DVec3& v) {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

bool pressed(bool now, bool before) {
  return now && !before;
}

std::string tool_word(ModellerKind k) {
  switch (k) {
    case ModellerKind::pipes:
      return "pipes";
    case ModellerKind::landscape:
      return "landscape";
    case ModellerKind::blob:
      return "blob";
  }
  return "blob";
}

// The saved file of `mesh` (the Scene's own, or a simplified copy): a standard PLY with
// IMC's object comments (mesh/ply_meta.h): the modeller kind, the active object's transform (scene
// mode), exact colours and the pipe skeleton.
std::string object_file(const mesh::Mesh& mesh, const replica::Scene& scene) {
  mesh::ImcObjectMeta meta;
  switch (scene.creation().kind) {
    case ModellerKind::landscape:
      meta.kind = mesh::ObjectKind::landscape;
      break;
    case ModellerKind::pipes:
      meta.kind = mesh::ObjectKind::pipes;
      meta.pipes = scene.state().pipes.set;
      break;
    case ModellerKind::blob:
      meta.kind = scene.creation().shape == protocol::BlobShape::imported
                      ? mesh::ObjectKind::imported
                      : mesh::ObjectKind::blob;
      break;
  }
  // Scene mode: the active object's place in the room.
  const protocol::Transform& t = scene.objects().active_transform;
  meta.transform.position_m = {t.position[0], t.position[1], t.position[2]};
  meta.transform.rotation_wxyz = {t.rotation[0], t.rotation[1], t.rotation[2], t.rotation[3]};
  meta.transform.scale = t.scale;
  mesh::ImcPlyWriteOptions options;
  for (std::size_t m = 0; m < room::kMaterials; ++m) {
    const room::Rgba& c = room::kPalette[m].rgb;
    options.material_rgb[m] = {c[0], c[1], c[2]};
  }
  return mesh::write_imc_ply(mesh, meta, options);
}

}  // namespace

std::string save_file_name(const record::CivilTime& t, const std::string& tool) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "imc-%04d%02d%02d-%02d%02d%02d-", t.year, t.month, t.day, t.hour,
                t.minute, t.second);
  return std::string(buf).append(tool).append(".ply");
}

MasterCore::MasterCore(MasterOptions options)
    : options_(std::move(options)),
      grid_(mesh::SpatialGrid::cell_size_for(
          options_.quality_edge_length_m > 0 ? options_.quality_edge_length_m : 0.04f)),
      filter_(options_.input_filter),
      face_grid_(mesh::SpatialGrid::cell_size_for(
          options_.quality_edge_length_m > 0 ? options_.quality_edge_length_m : 0.04f)),
      pipe_radius_(options_.pipe_radius_m) {
  log_.initial_hash = scene_.hash();
}

std::vector<protocol::Command> MasterCore::start() {
  std::vector<protocol::Command> out;
  if (started_) return out;
  started_ = true;
  emit(protocol::SetQuality{.edge_length_m = options_.quality_edge_length_m}, out);
  set_radius(options_.initial_radius_m, out);
  emit(protocol::SetColor{.color = room::tool(static_cast<room::ToolId>(15)).color}, out);  // grass
  create(ModellerKind::landscape, protocol::BlobShape::none, out);
  if (options_.await_button) {
    message("Press a button on the joystick", 0, out);
    emit(protocol::InfoFixed{.fixed = true}, out);
    awaiting_button_ = true;
  } else {
    message(options_.welcome_text, 5000, out);
  }
  return out;
}

void MasterCore::resume(replica::Scene scene, record::CommandLog log) {
  scene_ = std::move(scene);
  log_ = std::move(log);
  started_ = true;
  awaiting_button_ = false;
  grid_ = mesh::SpatialGrid(mesh::SpatialGrid::cell_size_for(scene_.mesh().params().edge_length));
  grid_cursor_ = mesh::ChangeCursor{};
}

void MasterCore::emit(protocol::Command command, std::vector<protocol::Command>& out) {
  protocol::set_check_data(command, scene_.last_seq() + 1, scene_.hash());
  if (auto* a = std::get_if<Action>(&command)) fill_vertex_check(*a);
  // OBJECT (and any undo, which may bring back another object) can change which mesh
  // is active: the picking grids start again from it.
  const bool rebuilds = std::holds_alternative<protocol::Create>(command) ||
                        std::holds_alternative<protocol::LoadMesh>(command) ||
                        std::holds_alternative<protocol::Reset>(command) ||
                        std::holds_alternative<protocol::ObjectCommand>(command);
  const bool undoes = std::holds_alternative<protocol::Undo>(command) ||
                      std::holds_alternative<protocol::Redo>(command);
  const float edge_before = scene_.mesh().params().edge_length;
  const replica::ApplyResult applied = scene_.apply(command);
  if (!applied) {  // a bug: the check data is the master's own; logged for the program
    log_lines_.push_back("master rejected its own command: " + applied.rejection().message());
    return;
  }
  log_.append(command, scene_.hash());
  // A new mesh, or an undo that brought back another edge length, needs a new picking
  // grid (an undone drag is in the change journal like any edit).
  if (rebuilds || (undoes && (scene_.mesh().params().edge_length != edge_before ||
                              !scene_.objects().is_default()))) {
    grid_ = mesh::SpatialGrid(mesh::SpatialGrid::cell_size_for(scene_.mesh().params().edge_length));
    grid_cursor_ = mesh::ChangeCursor{};
    face_grid_ = mesh::FaceGrid(grid_.cell_size());
    face_cursor_ = mesh::ChangeCursor{};
  }
  out.push_back(std::move(command));
}

void MasterCore::fill_vertex_check(Action& a) const {
  const mesh::Mesh& m = scene_.mesh();
  const mesh::VertexId v(a.vertex_id);
  if (a.vertex_id == protocol::kNoVertex || !m.is_live(v)) {
    a.vertex_id = protocol::kNoVertex;
    a.vertex_position = {};
    a.vertex_degree = 0;
    return;
  }
  const glm::vec3 p = m.position(v);
  a.vertex_position = {p.x, p.y, p.z};
  a.vertex_degree = m.degree(v);
}

base::Result<protocol::Command> MasterCore::submit(protocol::Command command) {
  if (!protocol::is_replicated(command)) {
    return base::Error{base::ErrorKind::bad_value,
                       "submit",
                       {},
                       "command",
                       "a replicated command",
                       std::string(protocol::command_name(command))};
  }
  std::vector<protocol::Command> out;
  const std::uint64_t before = scene_.last_seq();
  emit(std::move(command), out);
  if (out.empty() || scene_.last_seq() == before) {
    return base::Error{base::ErrorKind::bad_value,         "submit",  {}, "command",
                       "applicable to the master's scene", "rejected"};
  }
  return std::move(out.back());
}

std::vector<protocol::Command> MasterCore::use_tool(room::ToolId id) {
  std::vector<protocol::Command> out = start();
  if (scene_.is_shut_down() ||
      static_cast<std::uint32_t>(id) >= static_cast<std::uint32_t>(room::ToolId::count))
    return out;
  activate_tool(id, out);
  return out;
}

void MasterCore::set_recent_saves(std::vector<SavedMesh> saves) {
  if (saves.size() > room::kLoadSlots) saves.resize(room::kLoadSlots);
  saves_ = std::move(saves);
}

std::vector<std::string> MasterCore::take_log() {
  return std::exchange(log_lines_, {});
}

std::vector<SaveRequest> MasterCore::take_save_requests() {
  return std::exchange(save_requests_, {});
}

protocol::Bytes MasterCore::snapshot() const {
  snapshot_raw_.seq = scene_.last_seq();
  snapshot_raw_.state_hash = scene_.hash();
  scene_.to_bytes_into(snapshot_raw_.raw);
  return snapshot_encoder_.encode(snapshot_raw_,
                                  replica::Scene::snapshot_sections(snapshot_raw_.raw));
}

std::vector<protocol::Command> MasterCore::on_input(const InputFrame& raw) {
  if (scene_.is_shut_down()) return {};
  const InputFrame frame = filter_.apply(raw);  // before anything reads the poses
  std::vector<protocol::Command> out = start();
  const double dt_s = have_previous_ && frame.timestamp_us > previous_.timestamp_us
                          ? static_cast<double>(frame.timestamp_us - previous_.timestamp_us) * 1e-6
                          : 0.0;
  const bool any_now = frame.buttons.trigger_pressed() || frame.buttons.pull_out ||
                       frame.buttons.push_in || frame.buttons.cursor_up ||
                       frame.buttons.cursor_down;
  if (awaiting_button_ && any_now) {
    awaiting_button_ = false;
    swallow_until_release_ = true;
    emit(protocol::InfoFixed{.fixed = false}, out);
    message(options_.welcome_text, 5000, out);
  }
  if (swallow_until_release_ && !any_now) swallow_until_release_ = false;
  if (awaiting_button_ || swallow_until_release_) {
    // Before the joystick is adopted nothing acts; the adopting press is no action.
    previous_ = frame;
    have_previous_ = true;
    return out;
  }
  // Everything that acts on the mesh sees the hand in the active object's own frame; the
  // tools on the shelves and the grab see the room.
  const ObjectFrame object = active_frame();
  update_cursor(object.to_local(frame));
  pointing_world_ = picking_direction(frame);
  if (!object.is_identity()) {
    const DVec3 shown = object.to_world({shown_cursor_[0], shown_cursor_[1], shown_cursor_[2]});
    shown_cursor_ = to_vec3(shown);
  }
  handle_tools(frame, out);
  if (object_mode_) {
    handle_objects(frame, out);
  } else {
    handle_cursor_size(frame, out);
    handle_modelling(active_frame().to_local(frame), dt_s, out);
  }
  previous_ = frame;
  have_previous_ = true;
  return out;
}

DVec3 MasterCore::picking_direction(const InputFrame& frame) const {
  return options_.cursor_mode == CursorMode::eye_line
             ? normalized(sub(frame.joystick.position, frame.glasses.position))
             : normalized(rotate(frame.joystick.rotation, DVec3{0.0, 0.0, -1.0}));
}

void MasterCore::update_cursor(const InputFrame& frame) {
  const mesh::Mesh& m = scene_.mesh();
  grid_.update(m, grid_cursor_);
  const DVec3 hand = frame.joystick.position;
  const DVec3 dir = picking_direction(frame);
  pointing_ = dir;
  picked_ = protocol::kNoVertex;
  cursor_ = to_vec3(hand);
  shown_cursor_ = cursor_;
  if (scene_.creation().kind == ModellerKind::pipes && scene_.state().edit_mode != EditMode::paint)
    return;
  // While dragging, the selection is fixed: the cursor stays on the drag centre.
  if (scene_.state().drag.has_selection) {
    const mesh::VertexId c = scene_.state().drag.selection.centre;
    if (m.is_live(c)) {
      picked_ = c.idx;
      const glm::vec3 p = m.position(c);
      cursor_ = {p.x, p.y, p.z};
      shown_cursor_ = cursor_;
    }
    return;
  }
  mesh::Spotlight s;
  s.origin = glm::vec3(to_vec3(hand)[0], to_vec3(hand)[1], to_vec3(hand)[2]);
  s.direction =
      glm::vec3(static_cast<float>(dir[0]), static_cast<float>(dir[1]), static_cast<float>(dir[2]));
  s.max_distance = 1.5f;
  const mesh::VertexPick pick = mesh::pick_spotlight(grid_, s);
  if (pick.vertex.is_valid() && m.is_live(pick.vertex)) {
    picked_ = pick.vertex.idx;
    const glm::vec3 p = m.position(pick.vertex);
    cursor_ = {p.x, p.y, p.z};
    shown_cursor_ = cursor_;
    if (options_.surface_cursor) place_shown_cursor(s);
  }
}

// The shown cursor slides over the surface: where the picking ray meets it, as long as
// that point lies within the cursor radius of the picked vertex (the region the tool
// acts on); otherwise it stays on the vertex.
void MasterCore::place_shown_cursor(const mesh::Spotlight& s) {
  const mesh::Mesh& m = scene_.mesh();
  face_grid_.update(m, face_cursor_);
  const mesh::RayHit hit = face_grid_.raycast(m, s.origin, s.direction, s.max_distance);
  if (!hit.face.is_valid()) return;
  const glm::vec3 v(cursor_[0], cursor_[1], cursor_[2]);
  const glm::vec3 d = hit.position - v;
  const float r = scene_.state().cursor_radius_m;
  if (d.x * d.x + d.y * d.y + d.z * d.z > r * r) return;
  shown_cursor_ = {hit.position.x, hit.position.y, hit.position.z};
}

void MasterCore::handle_tools(const InputFrame& frame, std::vector<protocol::Command>& out) {
  const std::optional<room::ToolId> near_any = stroke_ ? std::nullopt
                                               : options_.tool_selection == ToolSelection::point
                                                   ? tool_pointed(frame)
                                                   : tool_near(frame.joystick.position);
  // Without pipe editing its tools are not there (older captures never met them).
  const std::optional<room::ToolId> near =
      near_any && !options_.pipe_edit && is_pipe_tool(*near_any) ? std::nullopt : near_any;
  if (near != highlighted_) {
    if (highlighted_)
      emit(protocol::ToolHighlight{.tool_id = static_cast<std::uint32_t>(*highlighted_),
                                   .highlighted = false},
           out);
    if (near) {
      emit(protocol::ToolHighlight{.tool_id = static_cast<std::uint32_t>(*near),
                                   .highlighted = true,
                                   .color = room::tool(*near).color},
           out);
    }
    highlighted_ = near;
  }
  const bool trigger = frame.buttons.trigger_pressed();
  const bool was = have_previous_ && previous_.buttons.trigger_pressed();
  if (pressed(trigger, was) && highlighted_) {
    trigger_on_tool_ = true;  // tools have priority over the object (thesis §2.3.3)
    activate_tool(*highlighted_, out);
  }
  if (!trigger) trigger_on_tool_ = false;
}

// Look-and-point: the tool the wand's picking ray (the cursor's line) meets first,
// unless the mesh's surface is in front of it on that ray.
std::optional<room::ToolId> MasterCore::tool_pointed(const InputFrame& frame) {
  const std::optional<PointedTool> t = tool_pointed_at(frame.joystick.position, pointing_world_);
  if (!t) return std::nullopt;
  const mesh::Mesh& m = scene_.mesh();
  face_grid_.update(m, face_cursor_);
  const ObjectFrame object = active_frame();  // the mesh is in its own frame
  const DVec3 o = object.to_local(frame.joystick.position);
  const double range = t->distance_m / object.scale;
  const mesh::RayHit hit = face_grid_.raycast(
      m, glm::vec3(static_cast<float>(o[0]), static_cast<float>(o[1]), static_cast<float>(o[2])),
      glm::vec3(static_cast<float>(pointing_[0]), static_cast<float>(pointing_[1]),
                static_cast<float>(pointing_[2])),
      range);
  if (hit.face.is_valid() && hit.t < range) return std::nullopt;
  return t->id;
}

void MasterCore::activate_tool(room::ToolId id, std::vector<protocol::Command>& out) {
  const std::size_t first = out.size();
  run_tool(id, out);
  if (options_.help_images) show_help(id, first, out);
}

// The image travels inline (image_bytes), so a replica needs no asset files; it is not
// sent again while the info screen already shows it.
void MasterCore::show_help(room::ToolId id, std::size_t first,
                           std::vector<protocol::Command>& out) {
  const bool selected = std::any_of(
      out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
      [](const protocol::Command& c) { return std::holds_alternative<protocol::ToolSelect>(c); });
  const std::optional<room::HelpImage> help = room::help_image(id);
  if (!selected || !help) return;
  const replica::InfoScreenState& info = scene_.state().info;
  if (info.texture_id == help->image_id && !info.texture_bytes.empty()) return;
  emit(protocol::InfoTexture{.image_id = help->image_id,
                             .image_bytes = protocol::Bytes(help->png.begin(), help->png.end())},
       out);
}

void MasterCore::run_tool(room::ToolId id, std::vector<protocol::Command>& out) {
  const auto raw = static_cast<std::uint32_t>(id);
  auto select = [&] { emit(protocol::ToolSelect{.tool_id = raw}, out); };
  // Every tool but the object tools (and the cursor size) leaves the grab tool.
  if (id != room::ToolId::grab_object && id != room::ToolId::duplicate_object &&
      id != room::ToolId::delete_object && id != room::ToolId::cursor_bigger &&
      id != room::ToolId::cursor_smaller && id != room::ToolId::undo && id != room::ToolId::redo)
    object_mode_ = false;
  if (is_pipe_tool(id)) return arm_pipe_tool(id, out);
  if (id != room::ToolId::cursor_bigger && id != room::ToolId::cursor_smaller) pipe_tool_.reset();
  auto mode = [&](EditMode m, const char* text) {
    emit(protocol::SetEditMode{.mode = m}, out);
    select();
    message(text, kToolMessageMs, out);
  };
  switch (id) {
    case room::ToolId::cursor_bigger:
      set_radius(scene_.state().cursor_radius_m * options_.radius_step, out);
      return;
    case room::ToolId::cursor_smaller:
      set_radius(scene_.state().cursor_radius_m / options_.radius_step, out);
      return;
    case room::ToolId::sculpt_mode:
      return mode(EditMode::sculpt, "Sculpt mode");
    case room::ToolId::paint_mode:
      return mode(EditMode::paint, "Paint mode");
    case room::ToolId::drag_mode:
      return mode(EditMode::drag, "Drag mode");
    case room::ToolId::save:
      return request_save(object_file(scene_.mesh(), scene_), out);
    case room::ToolId::pipes:
      select();
      return create(ModellerKind::pipes, protocol::BlobShape::none, out);
    case room::ToolId::landscape:
      select();
      return create(ModellerKind::landscape, protocol::BlobShape::none, out);
    case room::ToolId::blob_cube:
      select();
      return create(ModellerKind::blob, protocol::BlobShape::cube, out);
    case room::ToolId::blob_sphere:
      select();
      return create(ModellerKind::blob, protocol::BlobShape::sphere, out);
    case room::ToolId::blob_cylinder:
      select();
      return create(ModellerKind::blob, protocol::BlobShape::cylinder, out);
    case room::ToolId::blob_cone:
      select();
      return create(ModellerKind::blob, protocol::BlobShape::cone, out);
    case room::ToolId::blob_pyramid:
      select();
      return create(ModellerKind::blob, protocol::BlobShape::pyramid, out);
    case room::ToolId::reset:
      emit(protocol::Reset{}, out);
      return message("Reset", kToolMessageMs, out);
    case room::ToolId::undo:  // the Scene shows "Undo: drag" (or "Nothing to undo")
      select();
      return emit(protocol::Undo{}, out);
    case room::ToolId::redo:
      select();
      return emit(protocol::Redo{}, out);
    case room::ToolId::colour_previous:
      return step_colour(false, raw, out);
    case room::ToolId::colour_next:
      return step_colour(true, raw, out);
    case room::ToolId::grab_object:
      if (!options_.scene_mode) return;
      object_mode_ = true;
      grabbing_ = false;
      select();
      return message("Grab: point at an object, hold the trigger to move it", kToolMessageMs, out);
    case room::ToolId::duplicate_object: {
      if (!options_.scene_mode) return;
      protocol::Transform t = scene_.objects().active_transform;
      t.position[0] += kDuplicateOffsetM;  // beside the original, to the right
      select();
      object_command(protocol::ObjectOp::duplicate, scene_.objects().active_id, t,
                     protocol::kNoVertex, out);
      return message("Duplicated", kToolMessageMs, out);
    }
    case room::ToolId::delete_object:
      if (!options_.scene_mode) return;
      select();
      object_command(protocol::ObjectOp::remove, scene_.objects().active_id, {},
                     protocol::kNoVertex, out);
      return message("Object deleted", kToolMessageMs, out);
    case room::ToolId::count:
      return;
    default:
      break;
  }
  if (raw >= static_cast<std::uint32_t>(room::ToolId::load_0)) {
    const std::size_t slot = raw - static_cast<std::uint32_t>(room::ToolId::load_0);
    if (slot >= saves_.size())
      return message("No saved mesh in slot " + std::to_string(slot + 1), kToolMessageMs, out);
    const SavedMesh& s = saves_[slot];
    if (options_.load_as_saved) return load_saved(s, raw, out);
    // An imported mesh is centred on its own origin: in scene mode its object stands
    // within reach, beside where new blobs appear.
    new_object_for_tool(out, kLoadPlace);
    emit(protocol::LoadMesh{.format = s.format, .name = s.name, .bytes = s.bytes}, out);
    select();
    return message("Loaded " + s.name, kToolMessageMs, out);
  }
  // A palette colour: current colour, and painting is what it is for (thesis Figure 4.9).
  emit(protocol::SetColor{.color = room::tool(id).color}, out);
  emit(protocol::SetEditMode{.mode = EditMode::paint}, out);
  select();
}

void MasterCore::request_save(std::string ply_bytes, std::vector<protocol::Command>& out,
                              std::string_view suffix) {
  SaveRequest r;
  r.tool = tool_word(scene_.creation().kind).append(suffix);
  r.ply_bytes = std::move(ply_bytes);
  // The gallery's entry on every instance (no mesh bytes: each renders its own).
  // The name is a function of the input, never of the clock the file name uses.
  const std::string name = r.tool + " " + std::to_string(++saves_made_);
  r.gallery_name = name;
  save_requests_.push_back(std::move(r));
  if (options_.gallery_after_write) return;  // the program says how the write went
  emit(protocol::MeshSaved{.name = name}, out);
  message("Mesh saved", kToolMessageMs, out);
}

base::Status MasterCore::save_reduced(float keep_fraction) {
  const auto refuse = [](std::string why) {
    return base::Error{
        base::ErrorKind::invalid_argument, "save at reduced quality", {}, std::move(why)};
  };
  if (!options_.gallery_after_write)
    return refuse("needs the mesh library (the program reports the write)");
  if (!(keep_fraction > 0.0f && keep_fraction < 1.0f)) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", static_cast<double>(keep_fraction) * 100.0);
    return refuse(std::string("keep between 0 and 100 % of the faces, got ") + got + " %");
  }
  // A pipe's skeleton names every ring vertex: pipes are saved whole.
  if (scene_.creation().kind == ModellerKind::pipes) return refuse("pipes are saved whole");
  mesh::Mesh reduced = scene_.mesh();
  const std::uint32_t faces = reduced.face_count();
  mesh::SimplifyOptions o;
  o.target_faces = std::max<std::uint32_t>(
      4, static_cast<std::uint32_t>(static_cast<double>(faces) * keep_fraction));
  if (o.target_faces >= faces)
    return refuse("the mesh has only " + std::to_string(faces) + " faces");
  auto stats = mesh::simplify(reduced, o);
  if (!stats) return std::move(stats).error();
  std::vector<protocol::Command> none;  // gallery_after_write: request_save sends nothing
  const auto percent = static_cast<int>(keep_fraction * 100.0f + 0.5f);
  request_save(object_file(reduced, scene_), none, "-" + std::to_string(percent) + "pct");
  return base::Ok{};
}

// A load tool, as saved (MasterOptions::load_as_saved): the master reads the file first.
// One that does not parse is a message and changes nothing. A file with IMC's object
// comments comes back as it was (LOAD_MESH ply_object, its object at the file's
// transform; ply_room in a one-object session, which has no object transforms); any
// other file loads as before, a new blob of the standard size beside the blobs.
void MasterCore::load_saved(const SavedMesh& s, std::uint32_t tool_id,
                            std::vector<protocol::Command>& out) {
  const std::string_view text(reinterpret_cast<const char*>(s.bytes.data()), s.bytes.size());
  protocol::LoadMesh load{.format = s.format, .name = s.name, .bytes = s.bytes};
  protocol::Transform place = kLoadPlace;
  base::Status readable = base::Ok{};
  if (s.format == protocol::MeshFormat::obj) {
    if (auto data = mesh::parse_obj(text, s.name); !data) readable = std::move(data).error();
  } else if (auto file = mesh::read_imc_ply(text, s.name); !file) {
    readable = std::move(file).error();
  } else if (file->meta) {
    const mesh::ObjectTransform& t = file->meta->transform;
    load.format =
        options_.scene_mode ? protocol::MeshFormat::ply_object : protocol::MeshFormat::ply_room;
    place = protocol::Transform{
        {t.position_m.x, t.position_m.y, t.position_m.z},
        {t.rotation_wxyz[0], t.rotation_wxyz[1], t.rotation_wxyz[2], t.rotation_wxyz[3]},
        t.scale};
  }
  if (!readable) {
    emit(protocol::InfoMessage{.text = "Cannot load " + readable.error().message(),
                               .color = {1.0f, 0.3f, 0.3f, 1.0f},
                               .duration_ms = 2 * kToolMessageMs},
         out);
    return;
  }
  new_object_for_tool(out, place);
  emit(std::move(load), out);
  emit(protocol::ToolSelect{.tool_id = tool_id}, out);
  message("Loaded " + s.name, kToolMessageMs, out);
}

// The palette entry after (or before) the Scene's colour; from a colour off the palette
// (the GUI's picker) the first (or last) entry. Painting is what it is for.
void MasterCore::step_colour(bool forward, std::uint32_t tool_id,
                             std::vector<protocol::Command>& out) {
  const auto palette = room::palette();
  const std::size_t n = palette.size();
  const std::optional<std::size_t> at = room::palette_index(scene_.state().color);
  const std::size_t next = at ? (forward ? *at + 1 : *at + n - 1) % n : (forward ? 0 : n - 1);
  emit(protocol::SetColor{.color = palette[next].rgb}, out);
  emit(protocol::SetEditMode{.mode = EditMode::paint}, out);
  emit(protocol::ToolSelect{.tool_id = tool_id}, out);
  message("Colour: " + std::string(palette[next].name), kToolMessageMs, out);
}

void MasterCore::handle_cursor_size(const InputFrame& frame, std::vector<protocol::Command>& out) {
  const Buttons& b = frame.buttons;
  const Buttons p = have_previous_ ? previous_.buttons : Buttons{};
  if (options_.pipe_edit && scene_.creation().kind == ModellerKind::pipes) {
    if (pressed(b.cursor_up, p.cursor_up)) step_pipe_radius(true, out);
    if (pressed(b.cursor_down, p.cursor_down)) step_pipe_radius(false, out);
    return;
  }
  if (pressed(b.cursor_up, p.cursor_up))
    set_radius(scene_.state().cursor_radius_m * options_.radius_step, out);
  if (pressed(b.cursor_down, p.cursor_down))
    set_radius(scene_.state().cursor_radius_m / options_.radius_step, out);
}

float MasterCore::min_radius() const {
  if (!options_.landscape_cover_min || scene_.creation().kind != ModellerKind::landscape)
    return options_.min_radius_m;
  const mesh::TessellationParams& p = scene_.mesh().params();
  return std::max(options_.min_radius_m, landscape_min_radius(p.edge_length, p.split_ratio));
}

float landscape_min_radius(float edge_length_m, float split_ratio) {
  return 1.1f * split_ratio * edge_length_m;
}

void MasterCore::set_radius(float radius_m, std::vector<protocol::Command>& out) {
  const float r = std::clamp(radius_m, min_radius(), options_.max_radius_m);
  if (r == scene_.state().cursor_radius_m && scene_.last_seq() > 0) return;
  emit(protocol::SetCursorRadius{.radius_m = r}, out);
}

Action MasterCore::make_action(std::uint8_t button, const InputFrame& frame) const {
  Action a;
  a.button = button;
  a.position = cursor_;
  a.rotation = {static_cast<float>(frame.joystick.rotation[0]),
                static_cast<float>(frame.joystick.rotation[1]),
                static_cast<float>(frame.joystick.rotation[2]),
                static_cast<float>(frame.joystick.rotation[3])};
  // The cursor's radius in the active object's frame (a scaled object is edited at the
  // size the user sees).
  const float scale = scene_.objects().active_transform.scale;
  // Pipe editing: a pipe stroke's radius is the drawing radius.
  const float radius = options_.pipe_edit && scene_.creation().kind == ModellerKind::pipes
                           ? pipe_radius_
                           : scene_.state().cursor_radius_m;
  a.radius = scale == 1.0f ? radius : radius / scale;
  a.vertex_id = picked_;
  a.piece_id = scene_.state().selected_piece;
  // The Scene's colour is RGB; a landscape paints the material nearest to it (its
  // vertex colours are sand/grass/rock/snow weights, thesis §2.4.3).
  a.color = scene_.creation().kind == ModellerKind::landscape
                ? room::landscape_weights(scene_.state().color)
                : scene_.state().color;
  return a;
}

void MasterCore::handle_modelling(const InputFrame& frame, double dt_s,
                                  std::vector<protocol::Command>& out) {
  const bool trigger = frame.buttons.trigger_pressed() && !trigger_on_tool_;
  const bool pipes = scene_.creation().kind == ModellerKind::pipes;
  const EditMode mode = scene_.state().edit_mode;
  const bool stroke_mode = pipes ? mode != EditMode::paint : mode == EditMode::drag;
  // A press of the paint trigger or of a sculpt button is one edit: its first ACTION
  // carries phase begin (which opens the edit on every instance), the rest move.
  const bool painting = trigger && mode == EditMode::paint;
  const protocol::SculptDirection sculpting =
      frame.buttons.pull_out || (trigger && mode == EditMode::sculpt)
          ? protocol::SculptDirection::outward
      : frame.buttons.push_in ? protocol::SculptDirection::inward
                              : protocol::SculptDirection::none;
  if (!painting || stroke_mode) paint_press_ = false;
  if (sculpting != sculpt_press_) sculpt_press_started_ = false;
  sculpt_press_ = sculpting;
  if (pipes && handle_pipe_tool(frame, out)) return;
  if (stroke_mode && (trigger || stroke_)) {
    Action a = make_action(kButtonTrigger, frame);
    if (!stroke_) {
      if (!pipes && picked_ == protocol::kNoVertex) return;  // nothing under the cursor to grab
      stroke_ = true;
      drag_hand_start_ = frame.joystick.position;
      drag_start_ = cursor_;
      emit(protocol::SetInUse{.in_use = true}, out);
      a.phase = DragPhase::begin;
    } else {
      a.phase = trigger ? DragPhase::move : DragPhase::end;
    }
    a.drag_start = drag_start_;
    const DVec3 moved = sub(frame.joystick.position, drag_hand_start_);
    a.drag_displacement = to_vec3({moved[0] * options_.drag_gain, moved[1] * options_.drag_gain,
                                   moved[2] * options_.drag_gain});
    if (pipes) a.position = to_vec3(frame.joystick.position);
    emit(a, out);
    if (a.phase == DragPhase::end) {
      stroke_ = false;
      emit(protocol::SetInUse{.in_use = false}, out);
    }
    return;
  }
  if (dt_s <= 0.0 || picked_ == protocol::kNoVertex || (pipes && mode != EditMode::paint)) return;
  if (trigger && mode == EditMode::paint) {
    Action a = make_action(kButtonTrigger, frame);
    a.strength =
        static_cast<float>(std::min(1.0, options_.paint_rate_per_s * dt_s * frame.buttons.trigger));
    a.phase = paint_press_ ? DragPhase::move : DragPhase::begin;
    paint_press_ = true;
    return emit(a, out);
  }
  const bool outward = frame.buttons.pull_out || (trigger && mode == EditMode::sculpt);
  const bool inward = frame.buttons.push_in && !outward;
  if (outward || inward) {
    Action a = make_action(outward ? kButtonPullOut : kButtonPushIn, frame);
    a.sculpt = outward ? protocol::SculptDirection::outward : protocol::SculptDirection::inward;
    a.strength = static_cast<float>(options_.sculpt_rate_m_per_s * dt_s /
                                    scene_.objects().active_transform.scale);
    a.phase = sculpt_press_started_ ? DragPhase::move : DragPhase::begin;
    sculpt_press_started_ = true;
    emit(a, out);
  }
}

void MasterCore::create(ModellerKind kind, protocol::BlobShape shape,
                        std::vector<protocol::Command>& out) {
  protocol::Create c;
  c.kind = kind;
  c.shape = shape;
  if (kind == ModellerKind::landscape) {
    c.centre = kLandscapeCentre;
    c.size_m = kLandscapeHalfExtentM;
  } else if (kind == ModellerKind::blob) {
    c.centre = kBlobCentre;
    c.size_m = 0.3f;
  }
  new_object_for_tool(out);
  emit(std::move(c), out);
  // A landscape's cursor covers more than one vertex (landscape_min_radius).
  if (options_.landscape_cover_min && kind == ModellerKind::landscape &&
      scene_.state().cursor_radius_m < min_radius())
    set_radius(min_radius(), out);
  if (scene_.state().edit_mode != EditMode::drag)
    emit(protocol::SetEditMode{.mode = EditMode::drag}, out);
  stroke_ = false;
  pipe_tool_.reset();
  message(kind == ModellerKind::pipes       ? "Pipe modeller"
          : kind == ModellerKind::landscape ? "Landscape modeller"
                                            : "Blob modeller",
          kToolMessageMs, out);
}

void MasterCore::message(std::string text, std::uint32_t duration_ms,
                         std::vector<protocol::Command>& out) {
  emit(
      protocol::InfoMessage{
          .text = std::move(text), .color = {1, 1, 1, 1}, .duration_ms = duration_ms},
      out);
}

}  // namespace imc::master

namespace imc::master {

// ---- scene mode -------------------------------------------------------------------------

void MasterCore::object_command(protocol::ObjectOp op, std::uint32_t id,
                                const protocol::Transform& t, std::uint32_t vertex,
                                std::vector<protocol::Command>& out) {
  protocol::ObjectCommand c{.op = op, .object_id = id, .transform = t, .vertex_id = vertex};
  const mesh::Mesh* m = id == scene_.objects().active_id ? &scene_.mesh() : nullptr;
  if (m == nullptr) {
    if (const replica::SceneObject* o = scene_.objects().find(id)) m = &o->mesh;
  }
  if (vertex != protocol::kNoVertex && m != nullptr && m->is_live(mesh::VertexId(vertex))) {
    const glm::vec3 p = m->position(mesh::VertexId(vertex));
    c.vertex_position = {p.x, p.y, p.z};
    c.vertex_degree = m->degree(mesh::VertexId(vertex));
  } else {
    c.vertex_id = protocol::kNoVertex;
  }
  emit(std::move(c), out);
}

void MasterCore::new_object_for_tool(std::vector<protocol::Command>& out,
                                     const protocol::Transform& place) {
  if (!options_.scene_mode) return;
  if (scene_.mesh().face_count() == 0 && scene_.state().pipes.set.pipes.empty()) {
    if (!(scene_.objects().active_transform == place))  // the empty object, moved there
      object_command(protocol::ObjectOp::grab, scene_.objects().active_id, place,
                     protocol::kNoVertex, out);
    return;
  }
  object_command(protocol::ObjectOp::add, scene_.objects().next_id, place, protocol::kNoVertex,
                 out);
}

std::optional<MasterCore::ObjectHit> MasterCore::object_pointed(const InputFrame& frame) {
  const DVec3& o = frame.joystick.position;
  std::optional<ObjectHit> best;
  double best_t = 0.0;
  auto consider = [&](std::uint32_t id, const protocol::Transform& t, const mesh::Mesh& m,
                      bool active) {
    const ObjectFrame f = ObjectFrame::of(t);
    const DVec3 lo = f.to_local(o);
    const DVec3 ld = f.direction_to_local(pointing_world_);
    const glm::vec3 origin(static_cast<float>(lo[0]), static_cast<float>(lo[1]),
                           static_cast<float>(lo[2]));
    const glm::vec3 dir(static_cast<float>(ld[0]), static_cast<float>(ld[1]),
                        static_cast<float>(ld[2]));
    const double range = kObjectReachM / f.scale;
    mesh::RayHit hit;
    if (active) {
      face_grid_.update(m, face_cursor_);
      hit = face_grid_.raycast(m, origin, dir, range);
    } else {
      hit = mesh::raycast(m, origin, dir, range);  // O(faces), on a press only
    }
    if (!hit.face.is_valid()) return;
    const double t_world = hit.t * f.scale;
    if (best && !(t_world < best_t)) return;  // ties: the lower id, met first
    ObjectHit h{id, protocol::kNoVertex};
    float nearest = 0.0f;
    for (mesh::VertexId v : m.face_vertices(hit.face)) {
      const glm::vec3 d = m.position(v) - hit.position;
      const float d2 = d.x * d.x + d.y * d.y + d.z * d.z;
      if (h.vertex == protocol::kNoVertex || d2 < nearest) {
        h.vertex = v.idx;
        nearest = d2;
      }
    }
    best = h;
    best_t = t_world;
  };
  // In id order, so equal distances go to the lower id whichever is active.
  const replica::ObjectTable& table = scene_.objects();
  bool active_done = false;
  for (const replica::SceneObject& p : table.parked) {
    if (!active_done && table.active_id < p.id) {
      consider(table.active_id, table.active_transform, scene_.mesh(), true);
      active_done = true;
    }
    consider(p.id, p.transform, p.mesh, false);
  }
  if (!active_done) consider(table.active_id, table.active_transform, scene_.mesh(), true);
  return best;
}

void MasterCore::handle_objects(const InputFrame& frame, std::vector<protocol::Command>& out) {
  const bool trigger = frame.buttons.trigger_pressed() && !trigger_on_tool_;
  const replica::ObjectTable& table = scene_.objects();
  if (trigger && !grabbing_) {
    const bool was = have_previous_ && previous_.buttons.trigger_pressed();
    if (was) return;  // a press that began elsewhere
    const std::optional<ObjectHit> hit = object_pointed(frame);
    if (!hit) return message("No object there", kToolMessageMs, out);
    if (hit->id != table.active_id)
      object_command(protocol::ObjectOp::select, hit->id, {}, hit->vertex, out);
    grabbing_ = true;
    grab_moves_ = 0;
    grab_object_ = ObjectFrame::of(scene_.objects().active_transform);
    grab_wand_ = frame.joystick;
    return;
  }
  if (trigger && grabbing_) {
    const protocol::Transform t = grabbed(grab_object_, grab_wand_, frame.joystick).transform();
    if (t == table.active_transform) return;
    object_command(grab_moves_ == 0 ? protocol::ObjectOp::grab : protocol::ObjectOp::transform,
                   table.active_id, t, protocol::kNoVertex, out);
    ++grab_moves_;
    return;
  }
  grabbing_ = false;
  // The cursor buttons scale the active object (each press its own edit).
  const Buttons& b = frame.buttons;
  const Buttons p = have_previous_ ? previous_.buttons : Buttons{};
  const bool up = pressed(b.cursor_up, p.cursor_up), down = pressed(b.cursor_down, p.cursor_down);
  if (up == down) return;
  protocol::Transform t = table.active_transform;
  const double step = up ? options_.radius_step : 1.0 / options_.radius_step;
  t.scale = static_cast<float>(std::clamp(static_cast<double>(t.scale) * step,
                                          static_cast<double>(replica::kMinObjectScale),
                                          static_cast<double>(replica::kMaxObjectScale)));
  if (t.scale == table.active_transform.scale) return;
  object_command(protocol::ObjectOp::grab, table.active_id, t, protocol::kNoVertex, out);
}

}  // namespace imc::master
