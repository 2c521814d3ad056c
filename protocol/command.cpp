#include "protocol/command.h"

#include <array>
#include <utility>

#include "protocol/bytes.h"

namespace imc::protocol {

using base::ErrorKind;
namespace {

// ---- the one layout definition, shared by Writer (encode) and Reader (decode) ------
// Writer methods never modify their arguments; encode() passes a const_cast'ed copy.
template <class S>
void vec3(S& s, const char* field, Vec3& v) {
  for (float& x : v) s.f32(field, x);
}
template <class S>
void quat(S& s, const char* field, Quat& v) {
  for (float& x : v) s.f32(field, x);
}

template <class S>
void fields(S& s, ServerShutdown& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
}
template <class S>
void fields(S& s, ToggleDebugMesh& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
}
template <class S>
void fields(S& s, Create& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.enumeration("kind", c.kind, ModellerKind::blob);
  s.enumeration("shape", c.shape, BlobShape::imported);
  vec3(s, "centre", c.centre);
  s.f32("size_m", c.size_m);
  s.enumeration("mesh_format", c.mesh_format, MeshFormat::ply);
  s.blob("mesh_bytes", c.mesh_bytes);
  s.string("mesh_reference", c.mesh_reference);
}
template <class S>
void fields(S& s, Action& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);  // wire: after seq, as in every replicated command
  s.u8("button", c.button);
  vec3(s, "position", c.position);
  quat(s, "rotation", c.rotation);
  s.f32("radius", c.radius);
  s.u32("vertex_id", c.vertex_id);
  vec3(s, "vertex_position", c.vertex_position);
  s.u32("vertex_degree", c.vertex_degree);
  s.u32("piece_id", c.piece_id);
  s.enumeration("phase", c.phase, DragPhase::end);
  vec3(s, "drag_start", c.drag_start);
  vec3(s, "drag_displacement", c.drag_displacement);
  s.enumeration("sculpt", c.sculpt, SculptDirection::inward);
  s.f32("strength", c.strength);
  quat(s, "color", c.color);
}
template <class S>
void fields(S& s, SetEditMode& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.enumeration("mode", c.mode, EditMode::paint);
}
template <class S>
void fields(S& s, SetSelectedPiece& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.u32("piece_id", c.piece_id);
}
template <class S>
void fields(S& s, SetDragging& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.boolean("dragging", c.dragging);
}
template <class S>
void fields(S& s, SetDraggingParams& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  vec3(s, "direction", c.direction);
  s.boolean("constrained", c.constrained);
  s.f32("falloff_m", c.falloff_m);
}
template <class S>
void fields(S& s, SetInUse& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.boolean("in_use", c.in_use);
}
template <class S>
void fields(S& s, SetColor& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  quat(s, "color", c.color);
}
template <class S>
void fields(S& s, LoadMesh& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.enumeration("format", c.format, MeshFormat::ply_room);
  s.string("name", c.name);
  s.blob("bytes", c.bytes);
}
template <class S>
void fields(S& s, SetQuality& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.f32("edge_length_m", c.edge_length_m);
}
template <class S>
void fields(S& s, Reset& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
}
template <class S>
void fields(S& s, SetCursorRadius& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.f32("radius_m", c.radius_m);
}
template <class S>
void fields(S& s, MeshSaved& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.string("name", c.name);
}
template <class S>
void fields(S& s, Undo& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
}
template <class S>
void fields(S& s, Redo& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
}
template <class S>
void fields(S& s, SetUndoLimits& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.u32("max_edits", c.max_edits);
  s.u64("max_bytes", c.max_bytes);
}
template <class S>
void fields(S& s, ObjectCommand& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.enumeration("op", c.op, ObjectOp::grab);
  s.u32("object_id", c.object_id);
  vec3(s, "position", c.transform.position);
  quat(s, "rotation", c.transform.rotation);
  s.f32("scale", c.transform.scale);
  s.u32("vertex_id", c.vertex_id);
  vec3(s, "vertex_position", c.vertex_position);
  s.u32("vertex_degree", c.vertex_degree);
}
template <class S>
void fields(S& s, PipeEdit& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.enumeration("op", c.op, PipeEditOp::radius);
  s.u32("pipe_id", c.pipe_id);
  s.u32("first", c.first);
  s.u32("last", c.last);
  s.boolean("from_front", c.from_front);
  s.f32("radius_m", c.radius_m);
  s.u32("vertex_id", c.vertex_id);
  vec3(s, "vertex_position", c.vertex_position);
  s.u32("vertex_degree", c.vertex_degree);
}
template <class S>
void fields(S& s, ToolMode& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.u32("tool_set", c.tool_set);
}
template <class S>
void fields(S& s, ToolSelect& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.u32("tool_id", c.tool_id);
}
template <class S>
void fields(S& s, ToolHighlight& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.u32("tool_id", c.tool_id);
  s.boolean("highlighted", c.highlighted);
  quat(s, "color", c.color);
}
template <class S>
void fields(S& s, InfoMessage& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.string("text", c.text);
  quat(s, "color", c.color);
  s.u32("duration_ms", c.duration_ms);
}
template <class S>
void fields(S& s, InfoTexture& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.u32("image_id", c.image_id);
  s.blob("image_bytes", c.image_bytes);
}
template <class S>
void fields(S& s, InfoFixed& c) {
  s.u64("seq", c.seq);
  s.u64("pre_state_hash", c.pre_state_hash);
  s.boolean("fixed", c.fixed);
}
template <class S>
void fields(S& s, Hello& c) {
  s.u32("application_id", c.application_id);
  s.u16("protocol_version", c.protocol_version);
  s.string("build_id", c.build_id);
}
template <class S>
void fields(S& s, Welcome& c) {
  s.u32("application_id", c.application_id);
  s.u16("protocol_version", c.protocol_version);
  s.string("build_id", c.build_id);
  s.u32("client_id", c.client_id);
}
template <class S>
void fields(S& s, Reject& c) {
  s.u16("protocol_version", c.protocol_version);
  s.string("reason", c.reason);
}
template <class S>
void fields(S& s, SnapshotRequest& c) {
  s.u64("last_applied_seq", c.last_applied_seq);
}
template <class S>
void fields(S& s, Snapshot& c) {
  s.blob("blob", c.blob);
}
template <class S>
void fields(S& s, ReplicaStatus& c) {
  s.u64("applied_seq", c.applied_seq);
  s.u64("state_hash", c.state_hash);
}
template <class S>
void fields(S& s, DivergenceReport& c) {
  s.u64("seq", c.seq);
  s.enumeration("command.category", c.command.category, Category::session);
  s.u8("command.command", c.command.command);
  std::uint32_t n = static_cast<std::uint32_t>(c.differences.size());
  s.count("differences", n, 12);  // three empty strings are 12 bytes
  if constexpr (std::is_same_v<S, Reader>) {
    if (!s.ok()) return;
    c.differences.resize(n);
  }
  for (Difference& d : c.differences) {
    s.string("difference.field", d.field);
    s.string("difference.expected", d.expected);
    s.string("difference.found", d.found);
  }
}

// ---- the command table: one row per variant alternative, in variant order ---------
struct Descriptor {
  Category category;
  std::uint8_t command;
  std::string_view name;
  bool server_only;
  bool replicated;
};

template <class E>
constexpr Descriptor row(Category cat, E cmd, std::string_view name, bool server_only,
                         bool replicated) {
  return {cat, static_cast<std::uint8_t>(cmd), name, server_only, replicated};
}

constexpr std::array<Descriptor, std::variant_size_v<Command>> kTable{{
    row(Category::system, SystemCommand::server_shutdown, "SERVER_SHUTDOWN", true, true),
    row(Category::system, SystemCommand::toggle_debug_mesh, "TOGGLE_DEBUG_MESH", true, true),
    row(Category::modeller, ModellerCommand::create, "CREATE", true, true),
    row(Category::modeller, ModellerCommand::action, "ACTION", true, true),
    row(Category::modeller, ModellerCommand::set_edit_mode, "SET_EDIT_MODE", true, true),
    row(Category::modeller, ModellerCommand::set_selected_piece, "SET_SELECTED_PIECE", true, true),
    row(Category::modeller, ModellerCommand::set_dragging, "SET_DRAGGING", true, true),
    row(Category::modeller, ModellerCommand::set_dragging_params, "SET_DRAGGING_PARAMS", true,
        true),
    row(Category::modeller, ModellerCommand::set_in_use, "SET_IN_USE", true, true),
    row(Category::modeller, ModellerCommand::set_color, "SET_COLOR", true, true),
    row(Category::modeller, ModellerCommand::load_mesh, "LOAD_MESH", true, true),
    row(Category::modeller, ModellerCommand::set_quality, "SET_QUALITY", true, true),
    row(Category::modeller, ModellerCommand::reset, "RESET", true, true),
    row(Category::modeller, ModellerCommand::set_cursor_radius, "SET_CURSOR_RADIUS", true, true),
    row(Category::modeller, ModellerCommand::mesh_saved, "MESH_SAVED", true, true),
    row(Category::modeller, ModellerCommand::undo, "UNDO", true, true),
    row(Category::modeller, ModellerCommand::redo, "REDO", true, true),
    row(Category::modeller, ModellerCommand::set_undo_limits, "SET_UNDO_LIMITS", true, true),
    row(Category::modeller, ModellerCommand::object, "OBJECT", true, true),
    row(Category::modeller, ModellerCommand::pipe_edit, "PIPE_EDIT", true, true),
    row(Category::tool_selector, ToolSelectorCommand::mode, "MODE", true, true),
    row(Category::tool_selector, ToolSelectorCommand::select, "SELECT", true, true),
    row(Category::tool_selector, ToolSelectorCommand::highlight, "HIGHLIGHT", true, true),
    row(Category::info_screen, InfoScreenCommand::message, "MESSAGE", true, true),
    row(Category::info_screen, InfoScreenCommand::texture, "TEXTURE", true, true),
    row(Category::info_screen, InfoScreenCommand::fixed, "FIXED", true, true),
    row(Category::session, SessionCommand::hello, "HELLO", false, false),
    row(Category::session, SessionCommand::welcome, "WELCOME", true, false),
    row(Category::session, SessionCommand::reject, "REJECT", true, false),
    row(Category::session, SessionCommand::snapshot_request, "SNAPSHOT_REQUEST", false, false),
    row(Category::session, SessionCommand::snapshot, "SNAPSHOT", true, false),
    row(Category::session, SessionCommand::status, "STATUS", false, false),
    row(Category::session, SessionCommand::divergence_report, "DIVERGENCE_REPORT", false, false),
}};

const Descriptor& describe(const Command& c) {
  return kTable[c.index()];
}

int find_row(std::uint8_t category, std::uint8_t command) {
  for (std::size_t i = 0; i < kTable.size(); ++i) {
    if (static_cast<std::uint8_t>(kTable[i].category) == category && kTable[i].command == command) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

template <std::size_t I>
base::Result<Command> decode_as(Reader& r) {
  std::variant_alternative_t<I, Command> value;
  fields(r, value);
  if (!r.expect_end("body")) return r.error();
  return Command{std::in_place_index<I>, std::move(value)};
}

template <std::size_t... I>
base::Result<Command> decode_index(std::size_t index, Reader& r, std::index_sequence<I...>) {
  using Fn = base::Result<Command> (*)(Reader&);
  static constexpr Fn kDecoders[] = {&decode_as<I>...};
  return kDecoders[index](r);
}

}  // namespace

CommandId command_id(const Command& c) {
  return {describe(c).category, describe(c).command};
}
std::string_view command_name(const Command& c) {
  return describe(c).name;
}
std::string_view command_name(CommandId id) {
  const int i = find_row(static_cast<std::uint8_t>(id.category), id.command);
  return i < 0 ? std::string_view("unknown") : kTable[static_cast<std::size_t>(i)].name;
}
std::string_view category_name(Category c) {
  switch (c) {
    case Category::separator:
      return "SEPARATOR";
    case Category::system:
      return "SYSTEM";
    case Category::modeller:
      return "MODELLER";
    case Category::tool_selector:
      return "TOOL_SELECTOR";
    case Category::info_screen:
      return "INFO_SCREEN";
    case Category::session:
      return "SESSION";
  }
  return "unknown";
}
bool is_server_only(const Command& c) {
  return describe(c).server_only;
}
bool is_replicated(const Command& c) {
  return describe(c).replicated;
}
std::uint64_t sequence_number(const Command& c) {
  if (!is_replicated(c)) return 0;
  return std::visit(
      [](const auto& v) -> std::uint64_t {
        if constexpr (requires { v.seq; })
          return v.seq;
        else
          return 0;
      },
      c);
}

std::uint64_t pre_state_hash(const Command& c) {
  if (!is_replicated(c)) return 0;
  return std::visit(
      [](const auto& v) -> std::uint64_t {
        if constexpr (requires { v.pre_state_hash; })
          return v.pre_state_hash;
        else
          return 0;
      },
      c);
}

void set_check_data(Command& c, std::uint64_t seq, std::uint64_t pre_state_hash) {
  if (!is_replicated(c)) return;
  std::visit(
      [&](auto& v) {
        if constexpr (requires {
                        v.seq;
                        v.pre_state_hash;
                      }) {
          v.seq = seq;
          v.pre_state_hash = pre_state_hash;
        }
      },
      c);
}

void encode_into(const Command& c, Bytes& out) {
  const Descriptor& d = describe(c);
  out.push_back(static_cast<std::uint8_t>(d.category));
  out.push_back(d.command);
  Writer w(out);
  std::visit([&w](const auto& v) { fields(w, const_cast<std::remove_cvref_t<decltype(v)>&>(v)); },
             c);
}

Bytes encode(const Command& c) {
  Bytes out;
  encode_into(c, out);
  return out;
}

base::Result<Command> decode(std::span<const std::uint8_t> bytes, const DecodeOptions& options) {
  Reader r(bytes, "command", options.base_offset, options.limits);
  std::uint8_t category = 0;
  std::uint8_t command = 0;
  r.u8("category", category);
  if (r.ok() && (category == 0 || category > static_cast<std::uint8_t>(Category::session))) {
    return base::Error{ErrorKind::unknown_category,
                       "command",
                       base::at_offset(options.base_offset),
                       "category",
                       "",
                       std::to_string(category)};
  }
  r.u8("command", command);
  if (!r.ok()) return r.error();
  const int index = find_row(category, command);
  if (index < 0) {
    return base::Error{ErrorKind::unknown_command,
                       "command",
                       base::at_offset(options.base_offset + 1),
                       "command",
                       std::string(category_name(static_cast<Category>(category))),
                       std::to_string(command)};
  }
  const Descriptor& d = kTable[static_cast<std::size_t>(index)];
  if (options.sender == Peer::client && d.server_only) {
    return base::Error{
        ErrorKind::server_only, "command", base::at_offset(options.base_offset), "command", "",
        std::string(d.name)};
  }
  r.enter_body(std::string(d.name));
  return decode_index(static_cast<std::size_t>(index), r,
                      std::make_index_sequence<std::variant_size_v<Command>>{});
}

base::Result<Command> decode(std::span<const std::uint8_t> bytes, const Limits& limits) {
  return decode(bytes, DecodeOptions{limits, Peer::server, 0});
}

}  // namespace imc::protocol
