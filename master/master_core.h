// MasterCore: the master's input-to-command logic (thesis §2.3-2.4, §4.1) around its own
// Scene and CommandLog. Every command it makes, from input frames or submitted by the
// GUI/program, gets its check data from the master's pre-state (seq, Scene hash, and
// for ACTION the picked vertex's id, position bits and degree), is applied through the
// same Scene::apply the replicas run, logged with its post hash, then returned for
// sending. Deterministic given the input stream: time comes only from InputFrame
// timestamps, dates and files are passed in. Single-threaded, no I/O.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "master/input_frame.h"
#include "master/object_frame.h"
#include "master/pose_filter.h"
#include "master/tool_selection.h"
#include "mesh/picking.h"
#include "mesh/spatial_grid.h"
#include "protocol/command.h"
#include "protocol/snapshot_blob.h"
#include "record/civil_time.h"
#include "record/command_log.h"
#include "replica/scene.h"

namespace imc::master {

enum class CursorMode : std::uint8_t {
  eye_line,           // the line from the eyes through the joystick (thesis Figure 2.12)
  joystick_rotation,  // the line from the joystick along its rotation (Figure 2.13)
};

// How a tool model is selected ([tools] selection, thesis §2.3.3 and §5.1).
enum class ToolSelection : std::uint8_t {
  touch,  // the wand within kToolPickRadiusM of the model (tool_near)
  point,  // the wand's ray at the model (tool_pointed_at), look-and-point
};

struct MasterOptions {
  float quality_edge_length_m = 0.04f;  // config [modeller]
  float initial_radius_m = 0.15f;
  float min_radius_m = 0.03f;  // landscapes keep several vertices selected (§4.1.2)
  float max_radius_m = 0.6f;
  float radius_step = 1.25f;          // cursor up multiplies, cursor down divides
  double sculpt_rate_m_per_s = 0.05;  // pull out / push in speed at full strength
  double paint_rate_per_s = 4.0;      // paint opacity per second
  double drag_gain = 1.0;             // joystick motion -> drag displacement
  CursorMode cursor_mode = CursorMode::eye_line;
  // The steady cursor ([input], docs/controls.md): the One Euro filter on the glasses and
  // wand before anything reads them, and the shown cursor on the surface where the
  // picking ray meets it (within the cursor radius of the picked vertex) instead of on
  // the vertex. Both off by default here (old captures); imc-master takes them from the
  // config, where they are on by default, and records them in its capture.
  PoseFilterOptions input_filter;
  bool surface_cursor = false;
  ToolSelection tool_selection = ToolSelection::touch;
  // On landscapes the cursor radius never goes below landscape_min_radius (thesis
  // §4.1.2: a radius under the collapse length selects single vertices). Off here (old
  // captures); imc-master turns it on and records it.
  bool landscape_cover_min = false;
  // Scene mode (docs/architecture.md §5 "Scene objects"): a modeller or load tool starts
  // a new object when the active one has a mesh, instead of replacing it, and the grab,
  // duplicate and delete tools work on objects. Off here (old captures); imc-master
  // turns it on ([modeller] scene_mode) and records it (capture version 5).
  bool scene_mode = false;
  // What the master shows on the info screen at start (a fixed message when the
  // program still waits for the user to pick a joystick).
  std::string welcome_text = "Welcome to IMC";
  // Show a fixed "press a button" message and ignore input until a button is pressed
  // (thesis Figure 4.7; the program sets it when a real joystick must be adopted).
  bool await_button = false;
  // The mesh library (issue 12 item 5): the save tool only asks for the save
  // (SaveRequest); the program sends MESH_SAVED and the info screen's "Saved ..." once the
  // file is durably written, or the reason it failed, as operator commands (recorded, so
  // the replay makes them too). Off here (older captures: the save tool itself sent
  // MESH_SAVED and "Mesh saved"); imc-master turns it on and records it (capture v5).
  bool gallery_after_write = false;
  // Help images (thesis §2.3.2, issue 15 item 6): selecting a tool also sends its help
  // image (room/help_images.h) as INFO TEXTURE, beside the tool's message. Off here
  // (older captures); imc-master turns it on and records it (capture version 6).
  bool help_images = false;
  // Load tools load an object as it was saved (issue 14 item 3): a file with IMC's
  // object comments (mesh/ply_meta.h) comes back as its modeller, at its place, size and
  // orientation, with its exact colours and, for pipes, its skeleton (LOAD_MESH format
  // ply_object, or ply_room in a one-object session); a file that does not parse is an
  // error on the info screen and changes nothing. Off here (older captures: every load
  // was a blob of radius 0.3 m at the load place); imc-master turns it on and records
  // it (capture version 7).
  bool load_as_saved = false;
  // Pipe editing (docs/controls.md "Pipe editing"): the pipe tools on the shelves (delete,
  // cut, shorten, pipe radius, segment radius) and the drawing radius, the radius new
  // pipes get (ACTION's radius in the pipe modeller) instead of the cursor radius, set
  // with cursor up / down while the pipe modeller is active. Off here (older captures:
  // pipes followed the cursor radius, the pipe tools do nothing); imc-master turns it on
  // and records it with the drawing radius (capture version 8).
  bool pipe_edit = false;
  float pipe_radius_m = 0.025f;
  float min_pipe_radius_m = 0.005f;
  float max_pipe_radius_m = 0.3f;
};

// A saved mesh the program offers for loading (the five most recent).
struct SavedMesh {
  std::string name;  // file name, shown in messages
  protocol::MeshFormat format = protocol::MeshFormat::ply;
  protocol::Bytes bytes;  // the whole file
};

// The user asked to save: the program writes `ply_bytes` to save_file_name(date, tool).
struct SaveRequest {
  std::string tool;          // "blob", "landscape", "pipes"
  std::string ply_bytes;     // the live mesh as an IMC object PLY (mesh/ply_meta.h write_imc_ply)
  std::string gallery_name;  // MESH_SAVED's name, e.g. "blob 2" (a function of the input)
};

// The smallest landscape cursor radius: 1.1 x the longest edge the tessellation keeps
// (split_ratio x L), so the sphere around any vertex reaches a neighbour (5.9 cm at the
// default 4 cm quality).
[[nodiscard]] float landscape_min_radius(float edge_length_m, float split_ratio);

// "imc-YYYYMMDD-HHMMSS-<tool>.ply" (fields zero-padded); the date is the caller's.
[[nodiscard]] std::string save_file_name(const record::CivilTime& when, const std::string& tool);

// What the joystick does (buttons as DESIGN.md §6; a trigger press near a tool model,
// or with look-and-point (ToolSelection::point) while the wand's ray meets one before
// the mesh, activates the tool instead, tools have priority over the object):
//   drag mode:   trigger = grab the picked vertex's region and drag it with the hand
//                (ACTION begin / move / end; landscapes move along +y only);
//   sculpt mode: trigger = continuous sculpt outwards;
//   paint mode:  trigger = paint with the current colour (opacity from the analog trigger);
//   pipes:       trigger = draw a stroke from the hand (extends an end it starts near);
//   any mode:    pull out / push in = sculpt (landscape: raise / lower) at the picked vertex;
//                cursor up / down = cursor radius x / / radius_step, clamped.
// One press of the trigger or a sculpt button is one edit of the undo history: a drag
// or pipe stroke's ACTION begin, a paint or sculpt press's first ACTION (phase begin,
// the rest move). The undo / redo tools send UNDO / REDO.
// Sculpt and paint amounts scale with the InputFrame interval, so the amount per second
// does not depend on the tracking rate.
class MasterCore {
 public:
  explicit MasterCore(MasterOptions options = {});

  // The start commands: quality, the default landscape, cursor radius, welcome message.
  std::vector<protocol::Command> start();
  // Continues a session from a rebuilt state (imc-master --resume): `scene` is the
  // state after `log`'s last entry (log.last_hash() == scene.hash(), checked by the
  // caller); start() then makes no commands and the next command is last_seq() + 1.
  // The input-side state (picking grid, presses) starts afresh.
  void resume(replica::Scene scene, record::CommandLog log);
  // One input frame -> the commands it causes (already applied and logged).
  std::vector<protocol::Command> on_input(const InputFrame& frame);
  // A GUI / programmatic command (modeller switch, reset, chat message, load...):
  // check data filled, applied, logged, returned. A command the master's own Scene
  // rejects (cannot happen for well-formed input) or a session command is an error.
  base::Result<protocol::Command> submit(protocol::Command command);

  // A GUI menu entry acting like clicking that tool model (modeller Pipes / Landscape /
  // Blob shapes, reset, save, load slot, modes, palette): the commands it caused.
  std::vector<protocol::Command> use_tool(room::ToolId id);

  // Save at reduced quality (the GUI's "Save at N %"): the active object simplified to
  // about `keep_fraction` of its faces (mesh/simplify: colour quadrics, sharp edges
  // kept) and saved like the save tool's file (a SaveRequest). It makes no command: what
  // the save changes in the Scene (MESH_SAVED, the info line) comes from the program as
  // operator commands once the file is written, so it needs gallery_after_write. Errors:
  // no gallery_after_write, a fraction outside (0, 1), pipes (saved whole), a mesh too
  // small to reduce.
  [[nodiscard]] base::Status save_reduced(float keep_fraction);
  // The program's list of recent saves (at most five are offered, newest first).
  void set_recent_saves(std::vector<SavedMesh> saves);
  [[nodiscard]] std::vector<SaveRequest> take_save_requests();
  // Lines for the program's log (e.g. a command its own Scene refused: a bug).
  [[nodiscard]] std::vector<std::string> take_log();

  [[nodiscard]] const replica::Scene& scene() const { return scene_; }
  [[nodiscard]] const MasterOptions& options() const { return options_; }
  // The load slots (set_recent_saves), newest first.
  [[nodiscard]] const std::vector<SavedMesh>& recent_saves() const { return saves_; }
  [[nodiscard]] const record::CommandLog& log() const { return log_; }
  [[nodiscard]] std::uint64_t last_seq() const { return scene_.last_seq(); }
  // Snapshot blob (protocol/snapshot_blob) of the current Scene, for resyncs and late
  // joiners. Recompresses only the segments that changed since the previous call.
  [[nodiscard]] protocol::Bytes snapshot() const;

  // View-only values for the sync buffer and the GUI.
  // Where the cursor is shown (room frame): the surface point with surface_cursor, else
  // the picked vertex (or the hand). ACTIONs carry the picked vertex's position (in the
  // active object's frame) either way.
  [[nodiscard]] const protocol::Vec3& cursor_position() const { return shown_cursor_; }
  [[nodiscard]] std::uint32_t picked_vertex() const { return picked_; }
  [[nodiscard]] std::optional<room::ToolId> highlighted_tool() const { return highlighted_; }
  // Pipe editing: the drawing radius (options().pipe_radius_m at start) and the pipe
  // tool the next trigger press uses, if one is armed.
  [[nodiscard]] float pipe_radius() const { return pipe_radius_; }
  [[nodiscard]] std::optional<room::ToolId> armed_pipe_tool() const { return pipe_tool_; }

 private:
  void emit(protocol::Command command, std::vector<protocol::Command>& out);
  void update_cursor(const InputFrame& frame);
  [[nodiscard]] DVec3 picking_direction(const InputFrame& frame) const;
  void place_shown_cursor(const mesh::Spotlight& s);
  void handle_tools(const InputFrame& frame, std::vector<protocol::Command>& out);
  [[nodiscard]] std::optional<room::ToolId> tool_pointed(const InputFrame& frame);
  void activate_tool(room::ToolId id, std::vector<protocol::Command>& out);
  void run_tool(room::ToolId id, std::vector<protocol::Command>& out);
  // After a tool's commands (from out[first]): its help image when it selected the tool.
  void show_help(room::ToolId id, std::size_t first, std::vector<protocol::Command>& out);
  void step_colour(bool forward, std::uint32_t tool_id, std::vector<protocol::Command>& out);
  void handle_modelling(const InputFrame& frame, double dt_s, std::vector<protocol::Command>& out);
  void handle_cursor_size(const InputFrame& frame, std::vector<protocol::Command>& out);
  // Scene mode: the grab tool's trigger (pick the object the ray meets, make it active,
  // move it with the wand) and its cursor buttons (scale the active object).
  void handle_objects(const InputFrame& frame, std::vector<protocol::Command>& out);
  struct ObjectHit {
    std::uint32_t id = 0;
    std::uint32_t vertex = protocol::kNoVertex;  // the hit face's corner nearest the hit
  };
  [[nodiscard]] std::optional<ObjectHit> object_pointed(const InputFrame& frame);
  // A modeller or load tool in scene mode: OBJECT add first when the active object has
  // a mesh (or pipes), so what the tool builds is a new object.
  void request_save(std::string ply_bytes, std::vector<protocol::Command>& out,
                    std::string_view suffix = {});
  void load_saved(const SavedMesh& s, std::uint32_t tool_id, std::vector<protocol::Command>& out);
  void new_object_for_tool(std::vector<protocol::Command>& out,
                           const protocol::Transform& place = {});
  void object_command(protocol::ObjectOp op, std::uint32_t id, const protocol::Transform& t,
                      std::uint32_t vertex, std::vector<protocol::Command>& out);
  [[nodiscard]] ObjectFrame active_frame() const {
    return ObjectFrame::of(scene_.objects().active_transform);
  }
  [[nodiscard]] protocol::Action make_action(std::uint8_t button, const InputFrame& frame) const;
  void create(protocol::ModellerKind kind, protocol::BlobShape shape,
              std::vector<protocol::Command>& out);
  void message(std::string text, std::uint32_t duration_ms, std::vector<protocol::Command>& out);
  void set_radius(float radius_m, std::vector<protocol::Command>& out);
  [[nodiscard]] float min_radius() const;
  void fill_vertex_check(protocol::Action& action) const;
  // Pipe editing (master/pipe_tools.cpp).
  [[nodiscard]] static bool is_pipe_tool(room::ToolId id);
  void arm_pipe_tool(room::ToolId id, std::vector<protocol::Command>& out);
  // The armed tool's edit at `hand` (active object's frame) on a new trigger press;
  // true when the press went to it (no stroke then).
  bool handle_pipe_tool(const InputFrame& frame, std::vector<protocol::Command>& out);
  void pipe_edit_at(room::ToolId tool, glm::vec3 hand, std::vector<protocol::Command>& out);
  void step_pipe_radius(bool up, std::vector<protocol::Command>& out);

  MasterOptions options_;
  replica::Scene scene_;
  record::CommandLog log_;  // initial_hash: the default Scene's
  std::vector<SavedMesh> saves_;
  std::vector<SaveRequest> save_requests_;
  std::vector<std::string> log_lines_;
  mutable protocol::SnapshotEncoder snapshot_encoder_;  // cache of the last snapshot, not state
  mutable protocol::SnapshotContents snapshot_raw_;     // its reused canonical-bytes buffer

  // Input-side state (not replicated; a function of the input stream).
  mesh::SpatialGrid grid_;
  mesh::ChangeCursor grid_cursor_;
  bool started_ = false;
  std::uint64_t saves_made_ = 0;  // names the MESH_SAVED gallery entries
  bool awaiting_button_ = false;
  bool swallow_until_release_ = false;  // the adopting press lasts until all are released
  bool have_previous_ = false;
  InputFrame previous_;
  protocol::Vec3 cursor_{};
  protocol::Vec3 shown_cursor_{};
  DVec3 pointing_{0.0, 0.0, -1.0};        // the picking ray's unit direction (update_cursor), local
  DVec3 pointing_world_{0.0, 0.0, -1.0};  // the same in the room frame
  // Scene mode, input side: the grab tool is on; a grab in progress, from where.
  bool object_mode_ = false;
  bool grabbing_ = false;
  int grab_moves_ = 0;
  ObjectFrame grab_object_;
  Pose grab_wand_;
  PoseFilter filter_;
  mesh::FaceGrid face_grid_;
  mesh::ChangeCursor face_cursor_;
  std::uint32_t picked_ = protocol::kNoVertex;
  std::optional<room::ToolId> highlighted_;
  bool trigger_on_tool_ = false;           // this trigger press went to a tool, not the mesh
  float pipe_radius_ = 0.025f;             // pipe editing: the drawing radius
  std::optional<room::ToolId> pipe_tool_;  // the armed pipe tool
  bool pipe_tool_press_ = false;           // this trigger press went to the armed pipe tool
  bool stroke_ = false;                    // a drag or pipe stroke is in progress
  bool paint_press_ = false;               // this trigger press has painted (later ACTIONs: move)
  protocol::SculptDirection sculpt_press_ = protocol::SculptDirection::none;
  bool sculpt_press_started_ = false;  // this sculpt press has sculpted
  DVec3 drag_hand_start_{};            // joystick position at drag begin
  protocol::Vec3 drag_start_{};        // cursor position at drag begin
};

}  // namespace imc::master
