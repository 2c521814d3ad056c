// The command model of the TCP stream (thesis §3.6.2.3): header (Category) + subheader
// (command id) + parameters, one plain struct per command, all in the Command variant.
// Every replicated command (SYSTEM, MODELLER, TOOL_SELECTOR, INFO_SCREEN) carries its
// sequence number `seq` and the master's pre-state hash (wire offsets 2 and 10). Plain
// values, no threads. The structs are the input of the replicated path (Scene::apply);
// the codec is not. Layout: command.cpp, specified in docs/wire/commands.md.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "base/error.h"
#include "protocol/limits.h"

namespace imc::protocol {

using Bytes = std::vector<std::uint8_t>;
using Vec3 = std::array<float, 3>;  // metres, room frame (DESIGN.md §6)
using Quat = std::array<float, 4>;  // unit quaternion, w first: (w, x, y, z)
using Rgba = std::array<float, 4>;  // linear colour, each 0..1

// Header byte. SEPARATOR is never a command; it marks sender boundaries (frame.h).
enum class Category : std::uint8_t {
  separator = 0,
  system = 1,
  modeller = 2,
  tool_selector = 3,
  info_screen = 4,
  session = 5,
};

// Subheader bytes, one enum per category.
enum class SystemCommand : std::uint8_t { server_shutdown = 1, toggle_debug_mesh = 2 };
enum class ModellerCommand : std::uint8_t {
  create = 1,
  action = 2,
  set_edit_mode = 3,
  set_selected_piece = 4,
  set_dragging = 5,
  set_dragging_params = 6,
  set_in_use = 7,
  set_color = 8,
  load_mesh = 9,
  set_quality = 10,
  reset = 11,
  set_cursor_radius = 12,
  mesh_saved = 13,
  undo = 14,
  redo = 15,
  set_undo_limits = 16,
  object = 17,
  pipe_edit = 18,
};
enum class ToolSelectorCommand : std::uint8_t { mode = 1, select = 2, highlight = 3 };
enum class InfoScreenCommand : std::uint8_t { message = 1, texture = 2, fixed = 3 };
enum class SessionCommand : std::uint8_t {
  hello = 1,
  welcome = 2,
  reject = 3,
  snapshot_request = 4,
  snapshot = 5,
  status = 6,
  divergence_report = 7,
};

// Header + subheader of one command, e.g. for logs and divergence reports.
struct CommandId {
  Category category = Category::system;
  std::uint8_t command = 0;
  bool operator==(const CommandId&) const = default;
};

enum class ModellerKind : std::uint8_t { pipes = 0, landscape = 1, blob = 2 };
enum class BlobShape : std::uint8_t {
  none = 0,  // pipes and landscape have no shape
  sphere = 1,
  cube = 2,
  cylinder = 3,
  cone = 4,
  pyramid = 5,
  imported = 6,  // mesh_bytes inline, or mesh_reference naming a bundled mesh
};
// ply_object and ply_room (LOAD_MESH only, protocol version 4): an IMC PLY loaded as it
// was saved (mesh/ply_meta.h): its modeller kind, exact colours, coordinates and, for
// pipes, the editable skeleton. ply_object keeps the file's coordinates as the object's
// own (scene mode: OBJECT add carries the file's transform); ply_room applies the file's
// transform to them (a one-object session has no object transforms).
enum class MeshFormat : std::uint8_t { none = 0, obj = 1, ply = 2, ply_object = 3, ply_room = 4 };
enum class EditMode : std::uint8_t { drag = 0, sculpt = 1, paint = 2 };
enum class DragPhase : std::uint8_t { none = 0, begin = 1, move = 2, end = 3 };  // move = continue
// Sculpt mode's fixed displacement: outward (pull out) or inward (push in).
enum class SculptDirection : std::uint8_t { none = 0, outward = 1, inward = 2 };

// ---- SYSTEM -------------------------------------------------------------------
struct ServerShutdown {
  std::uint64_t seq = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const ServerShutdown&) const = default;
};
struct ToggleDebugMesh {
  std::uint64_t seq = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const ToggleDebugMesh&) const = default;
};

// ---- MODELLER ------------------------------------------------------------------
// Replaces the scene with a new modeller (thesis: switching tools erases the scene).
struct Create {
  std::uint64_t seq = 0;
  ModellerKind kind = ModellerKind::blob;
  BlobShape shape = BlobShape::none;
  Vec3 centre{};     // where the initial shape sits
  float size_m = 0;  // radius / half extent of the initial shape (0 = default)
  MeshFormat mesh_format = MeshFormat::none;  // imported only
  Bytes mesh_bytes;                           // imported: the file's bytes inline (preferred) ...
  std::string mesh_reference;                 // ... or the name of a mesh every instance ships
  std::uint64_t pre_state_hash = 0;           // Scene hash before this command (wire: after seq)
  bool operator==(const Create&) const = default;
};

// One modelling step with the master's check data (DESIGN.md §5, thesis "extended
// action"). vertex_position holds the exact float bits of the master's pre-state vertex.
// ACTION's vertex_id when it names no vertex: the replica checks no vertex data then.
inline constexpr std::uint32_t kNoVertex = 0xFFFFFFFFu;

struct Action {
  std::uint64_t seq = 0;
  std::uint8_t button = 0;              // joystick button (DESIGN.md §6 numbering), 0 = none
  Vec3 position{};                      // cursor (display) position
  Quat rotation{1, 0, 0, 0};            // cursor rotation
  float radius = 0;                     // cursor radius, metres
  std::uint32_t vertex_id = kNoVertex;  // selected vertex on the master's pre-state
  Vec3 vertex_position{};               // its position, bit-exact
  std::uint32_t vertex_degree = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  std::uint32_t piece_id = 0;        // pipes: which pipe; others 0
  DragPhase phase = DragPhase::none;
  Vec3 drag_start{};         // cursor position when the drag began
  Vec3 drag_displacement{};  // position - drag_start, as the master computed it
  SculptDirection sculpt = SculptDirection::none;
  float strength = 0;  // sculpt step or paint opacity, as the mode reads it
  Rgba color{};        // paint colour (paint mode)
  bool operator==(const Action&) const = default;
};

struct SetEditMode {
  std::uint64_t seq = 0;
  EditMode mode = EditMode::drag;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetEditMode&) const = default;
};
struct SetSelectedPiece {
  std::uint64_t seq = 0;
  std::uint32_t piece_id = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetSelectedPiece&) const = default;
};
struct SetDragging {
  std::uint64_t seq = 0;
  bool dragging = false;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetDragging&) const = default;
};
// Drag constraints: landscapes drag along a fixed direction (2.5D heightmap).
struct SetDraggingParams {
  std::uint64_t seq = 0;
  Vec3 direction{0, 1, 0};           // unit; used when constrained
  bool constrained = false;          // true: displacement projected onto direction
  float falloff_m = 0;               // Gaussian falloff width of the selection (0 = radius)
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetDraggingParams&) const = default;
};
struct SetInUse {
  std::uint64_t seq = 0;
  bool in_use = false;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetInUse&) const = default;
};
struct SetColor {
  std::uint64_t seq = 0;
  Rgba color{};
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetColor&) const = default;
};
struct LoadMesh {
  std::uint64_t seq = 0;
  MeshFormat format = MeshFormat::ply;
  std::string name;                  // for logs and the info screen only
  Bytes bytes;                       // the whole file, inline
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const LoadMesh&) const = default;
};
struct SetQuality {
  std::uint64_t seq = 0;
  float edge_length_m = 0;           // target edge length of dynamic tessellation
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetQuality&) const = default;
};
struct Reset {
  std::uint64_t seq = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const Reset&) const = default;
};
struct SetCursorRadius {
  std::uint64_t seq = 0;
  float radius_m = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetCursorRadius&) const = default;
};
// The user saved the live mesh (the master writes the file; no mesh bytes travel).
// Every instance records `name` in the Scene's gallery of the last five saves and its
// program renders the thumbnail of its own, identical mesh as this command applies.
struct MeshSaved {
  std::uint64_t seq = 0;
  std::string name;  // what the gallery shows, e.g. "blob 2" (a function of the input)
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const MeshSaved&) const = default;
};

// Undo the newest edit of the Scene's history / redo the newest undone one
// (docs/architecture.md §5 "Undo and redo"). Checked like every command (seq and
// pre-state hash, which covers the history); with nothing to undo or redo the info
// screen says so and nothing else changes.
struct Undo {
  std::uint64_t seq = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const Undo&) const = default;
};
struct Redo {
  std::uint64_t seq = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const Redo&) const = default;
};
// The bounds of the undo history (config [undo]); the master sends it at start only when
// they differ from the Scene's defaults. The oldest edits are dropped first.
struct SetUndoLimits {
  std::uint64_t seq = 0;
  std::uint32_t max_edits = 0;
  std::uint64_t max_bytes = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const SetUndoLimits&) const = default;
};

// Scene mode (docs/architecture.md §5 "Scene objects"): the Scene holds several objects,
// each with its own modeller, mesh and transform; one of them is the active object that
// every modelling command (ACTION, CREATE, RESET, ...) edits, in its own frame. OBJECT
// names the object it changes and carries check data like ACTION's: a vertex of that
// object's mesh (kNoVertex: none), its exact position (object frame) and degree.
enum class ObjectOp : std::uint8_t {
  add = 0,        // a new, empty active object `object_id` (the Scene's next id) at `transform`
  select = 1,     // make object `object_id` the active one
  transform = 2,  // object `object_id` moves to `transform`
  duplicate = 3,  // a copy of object `object_id` at `transform`, the next id, becomes active
  remove = 4,     // object `object_id` is deleted (the active one: the newest other one
                  // becomes active, or a new empty object with the next id)
  grab = 5,       // as transform, and the first move of a grab: it opens an undo edit,
                  // the transforms after it (same object) join that edit
};
// Where an object stands: world = position + rotation * (scale * local). Unit
// quaternion (w, x, y, z); uniform scale > 0.
struct Transform {
  Vec3 position{};
  Quat rotation{1, 0, 0, 0};
  float scale = 1;
  bool operator==(const Transform&) const = default;
};
struct ObjectCommand {
  std::uint64_t seq = 0;
  ObjectOp op = ObjectOp::select;
  std::uint32_t object_id = 0;
  Transform transform;                  // add, transform, duplicate
  std::uint32_t vertex_id = kNoVertex;  // check data on object_id's mesh
  Vec3 vertex_position{};
  std::uint32_t vertex_degree = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const ObjectCommand&) const = default;
};

// Pipe editing (mesh/pipe_edit.h, docs/architecture.md §5 "Pipe editing"): one edit of
// pipe `pipe_id` of the active object's pipe modeller, with ACTION's check data (a
// vertex of that pipe, its exact position and degree; kNoVertex: none). Each PIPE_EDIT
// is one undoable edit. The arguments by op:
enum class PipeEditOp : std::uint8_t {
  remove = 0,   // delete the pipe (its entry stays, empty: ids never move)
  cut = 1,      // take out segment `first` and cap both parts; the back part is a new pipe
  shorten = 2,  // remove `first` segments at the front (from_front) or back end
  radius = 3,   // rings first..last (inclusive) to radius_m; all rings: the pipe's radius
};
struct PipeEdit {
  std::uint64_t seq = 0;
  PipeEditOp op = PipeEditOp::remove;
  std::uint32_t pipe_id = 0;
  std::uint32_t first = 0;              // cut: segment; shorten: count; radius: first ring
  std::uint32_t last = 0;               // radius: last ring; others 0
  bool from_front = false;              // shorten: at the front end instead of the back
  float radius_m = 0;                   // radius: the new radius, metres; others 0
  std::uint32_t vertex_id = kNoVertex;  // check data: a vertex of the pipe, pre-state
  Vec3 vertex_position{};
  std::uint32_t vertex_degree = 0;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const PipeEdit&) const = default;
};

// ---- TOOL_SELECTOR -------------------------------------------------------------
struct ToolMode {
  std::uint64_t seq = 0;
  std::uint32_t tool_set = 0;        // which set of tools is shown
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const ToolMode&) const = default;
};
struct ToolSelect {
  std::uint64_t seq = 0;
  std::uint32_t tool_id = 0;         // enlarged and rotated
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const ToolSelect&) const = default;
};
struct ToolHighlight {
  std::uint64_t seq = 0;
  std::uint32_t tool_id = 0;
  bool highlighted = false;
  Rgba color{};                      // e.g. the current colour on the colour tool
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const ToolHighlight&) const = default;
};

// ---- INFO_SCREEN ---------------------------------------------------------------
struct InfoMessage {
  std::uint64_t seq = 0;
  std::string text;  // UTF-8
  Rgba color{1, 1, 1, 1};
  std::uint32_t duration_ms = 0;     // 0 = until replaced
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const InfoMessage&) const = default;
};
// INFO TEXTURE's inline image: a PNG of at most kMaxInfoImageBytes, at most
// kMaxInfoImageSide pixels each way (replica/validation.h rejects anything else).
inline constexpr std::size_t kMaxInfoImageBytes = 256u << 10;
inline constexpr std::uint32_t kMaxInfoImageSide = 1024;
struct InfoTexture {
  std::uint64_t seq = 0;
  std::uint32_t image_id = 0;        // a bundled image when image_bytes is empty
  Bytes image_bytes;                 // or an encoded image (PNG) inline
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const InfoTexture&) const = default;
};
struct InfoFixed {
  std::uint64_t seq = 0;
  bool fixed = false;
  std::uint64_t pre_state_hash = 0;  // Scene hash before this command (wire: after seq)
  bool operator==(const InfoFixed&) const = default;
};

// ---- SESSION (not replicated, no seq of their own) ------------------------------
struct Hello {  // client -> server, first message
  std::uint32_t application_id = 0;
  std::uint16_t protocol_version = 0;
  std::string build_id;
  bool operator==(const Hello&) const = default;
};
struct Welcome {  // server -> client
  std::uint32_t application_id = 0;
  std::uint16_t protocol_version = 0;
  std::string build_id;
  std::uint32_t client_id = 0;  // the sender id the server uses for this client
  bool operator==(const Welcome&) const = default;
};
struct Reject {                        // server -> client, then the server closes
  std::uint16_t protocol_version = 0;  // the version the server speaks
  std::string reason;
  bool operator==(const Reject&) const = default;
};
struct SnapshotRequest {  // client -> server
  std::uint64_t last_applied_seq = 0;
  bool operator==(const SnapshotRequest&) const = default;
};
struct Snapshot {  // server -> client; blob per snapshot_blob.h (seq and hash inside)
  Bytes blob;
  bool operator==(const Snapshot&) const = default;
};
struct ReplicaStatus {  // client -> server
  std::uint64_t applied_seq = 0;
  std::uint64_t state_hash = 0;
  bool operator==(const ReplicaStatus&) const = default;
};
struct Difference {
  std::string field;
  std::string expected;
  std::string found;
  bool operator==(const Difference&) const = default;
};
struct DivergenceReport {  // client -> server
  std::uint64_t seq = 0;   // the rejected command's sequence number
  CommandId command;       // and its header + subheader
  std::vector<Difference> differences;
  bool operator==(const DivergenceReport&) const = default;
};

using Command = std::variant<ServerShutdown, ToggleDebugMesh,                      //
                             Create, Action, SetEditMode, SetSelectedPiece,        //
                             SetDragging, SetDraggingParams, SetInUse, SetColor,   //
                             LoadMesh, SetQuality, Reset, SetCursorRadius,         //
                             MeshSaved, Undo, Redo, SetUndoLimits, ObjectCommand,  //
                             PipeEdit,                                             //
                             ToolMode, ToolSelect, ToolHighlight,                  //
                             InfoMessage, InfoTexture, InfoFixed,                  //
                             Hello, Welcome, Reject, SnapshotRequest, Snapshot,    //
                             ReplicaStatus, DivergenceReport>;

// Who sent the bytes being decoded; a client may not send server-only commands.
enum class Peer : std::uint8_t { server, client };

[[nodiscard]] CommandId command_id(const Command& c);
// Upper-case wire name, e.g. "ACTION", "SERVER_SHUTDOWN", "HELLO".
[[nodiscard]] std::string_view command_name(const Command& c);
// Name of any (category, command) pair; "unknown" when there is none.
[[nodiscard]] std::string_view command_name(CommandId id);
[[nodiscard]] std::string_view category_name(Category c);
// Master -> replica only. Everything replicated, plus WELCOME, REJECT and SNAPSHOT.
// HELLO, SNAPSHOT_REQUEST, STATUS and DIVERGENCE_REPORT are client -> server.
[[nodiscard]] bool is_server_only(const Command& c);
// Replicated commands go through the command log and Scene::apply.
[[nodiscard]] bool is_replicated(const Command& c);
// The sequence number of a replicated command; 0 for session commands.
[[nodiscard]] std::uint64_t sequence_number(const Command& c);
// The master's Scene hash before a replicated command (every replicated command
// carries it, so a replica detects a divergence at the very next command); 0 for
// session commands. set_check_data fills seq and pre_state_hash of a replicated one.
[[nodiscard]] std::uint64_t pre_state_hash(const Command& c);
void set_check_data(Command& c, std::uint64_t seq, std::uint64_t pre_state_hash);

// Encoded command: category byte, command byte, the fields (docs/wire/commands.md).
[[nodiscard]] Bytes encode(const Command& c);
void encode_into(const Command& c, Bytes& out);  // appends

struct DecodeOptions {
  Limits limits{};
  Peer sender = Peer::server;     // client: server-only commands are an error
  std::uint64_t base_offset = 0;  // stream offset of bytes[0], for error messages
};
// One whole command; trailing bytes, unknown ids and out-of-range values are errors.
[[nodiscard]] base::Result<Command> decode(std::span<const std::uint8_t> bytes,
                                           const DecodeOptions& options);
[[nodiscard]] base::Result<Command> decode(std::span<const std::uint8_t> bytes,
                                           const Limits& limits);

}  // namespace imc::protocol
