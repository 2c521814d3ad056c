// Pipe editing on the master (docs/controls.md "Pipe editing"): the pipe tools arm one
// edit, the next trigger press in the pipe modeller makes it a PIPE_EDIT on the pipe
// nearest the hand (mesh/pipe_edit.h nearest_segment, within the cursor radius), and
// cursor up / down set the drawing radius. Input-side logic of MasterCore; the
// commands go through emit() like every other.
#include <algorithm>
#include <cstdio>

#include "master/master_core.h"
#include "mesh/pipe_edit.h"

namespace imc::master {
namespace {

constexpr std::uint32_t kPipeMessageMs = 3000;

const char* arming_text(room::ToolId id) {
  switch (id) {
    case room::ToolId::delete_pipe:
      return "Delete pipe: press the trigger at a pipe";
    case room::ToolId::cut_pipe:
      return "Cut pipe: press the trigger where to cut";
    case room::ToolId::shorten_pipe:
      return "Shorten pipe: press the trigger where it should end";
    case room::ToolId::pipe_radius:
      return "Pipe radius: press the trigger at a pipe";
    default:
      return "Segment radius: press the trigger at a pipe";
  }
}

std::string centimetres(float m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f cm", static_cast<double>(m) * 100.0);
  return buf;
}

}  // namespace

bool MasterCore::is_pipe_tool(room::ToolId id) {
  return id == room::ToolId::delete_pipe || id == room::ToolId::cut_pipe ||
         id == room::ToolId::shorten_pipe || id == room::ToolId::pipe_radius ||
         id == room::ToolId::segment_radius;
}

void MasterCore::arm_pipe_tool(room::ToolId id, std::vector<protocol::Command>& out) {
  if (!options_.pipe_edit) return;
  if (scene_.creation().kind != protocol::ModellerKind::pipes)
    return message("The pipe tools work in the pipe modeller", kPipeMessageMs, out);
  pipe_tool_ = id;
  emit(protocol::ToolSelect{.tool_id = static_cast<std::uint32_t>(id)}, out);
  message(arming_text(id), kPipeMessageMs, out);
}

bool MasterCore::handle_pipe_tool(const InputFrame& frame, std::vector<protocol::Command>& out) {
  const bool trigger = frame.buttons.trigger_pressed() && !trigger_on_tool_;
  if (pipe_tool_press_) {  // the rest of the press that made the edit draws nothing
    pipe_tool_press_ = trigger;
    return true;
  }
  const bool was = have_previous_ && previous_.buttons.trigger_pressed();
  if (!pipe_tool_ || stroke_ || !trigger || was) return false;
  const room::ToolId tool = *pipe_tool_;
  pipe_tool_.reset();
  pipe_tool_press_ = true;
  const DVec3& h = frame.joystick.position;
  pipe_edit_at(
      tool, glm::vec3(static_cast<float>(h[0]), static_cast<float>(h[1]), static_cast<float>(h[2])),
      out);
  return true;
}

void MasterCore::pipe_edit_at(room::ToolId tool, glm::vec3 hand,
                              std::vector<protocol::Command>& out) {
  const mesh::PipeSet& set = scene_.state().pipes.set;
  const float reach = scene_.state().cursor_radius_m;
  const std::optional<mesh::PipeSegmentRef> at = mesh::nearest_segment(set, hand, reach);
  if (!at) return message("No pipe there", kPipeMessageMs, out);
  const mesh::Pipe& pipe = set.pipes[at->pipe];
  const std::uint32_t segments = mesh::segment_count(pipe);
  protocol::PipeEdit e{.pipe_id = at->pipe};
  std::string done;
  switch (tool) {
    case room::ToolId::delete_pipe:
      e.op = protocol::PipeEditOp::remove;
      done = "Pipe deleted";
      break;
    case room::ToolId::cut_pipe:
      e.op = protocol::PipeEditOp::cut;
      e.first = segments < 3 ? at->segment : std::clamp(at->segment, 1u, segments - 2);
      done = "Pipe cut";
      break;
    case room::ToolId::shorten_pipe: {
      // From the nearer end up to and including the segment at the hand.
      e.op = protocol::PipeEditOp::shorten;
      const std::uint32_t from_front = at->segment + 1, from_back = segments - at->segment;
      e.from_front = from_front < from_back;
      e.first = std::min(std::min(from_front, from_back), segments > 0 ? segments - 1 : 0);
      done = "Pipe shortened";
      break;
    }
    case room::ToolId::pipe_radius:
      e.op = protocol::PipeEditOp::radius;
      e.first = 0;
      e.last = segments;
      e.radius_m = pipe_radius_;
      done = "Pipe radius " + centimetres(pipe_radius_);
      break;
    default: {  // segment_radius: the rings within the cursor, else the segment's two
      e.op = protocol::PipeEditOp::radius;
      e.first = at->segment;
      e.last = at->segment + 1;
      bool any = false;
      for (std::uint32_t i = 0; i < pipe.centreline.size(); ++i) {
        if (!(glm::length(pipe.centreline[i] - hand) <= reach)) continue;
        e.first = any ? std::min(e.first, i) : i;
        e.last = any ? std::max(e.last, i) : i;
        any = true;
      }
      e.radius_m = pipe_radius_;
      done = "Segment radius " + centimetres(pipe_radius_);
      break;
    }
  }
  // Check data: the pipe's first back-ring vertex, as ACTION's.
  const mesh::Mesh& m = scene_.mesh();
  if (!pipe.back.ring.empty() && m.is_live(pipe.back.ring[0])) {
    const mesh::VertexId v = pipe.back.ring[0];
    const glm::vec3 p = m.position(v);
    e.vertex_id = v.idx;
    e.vertex_position = {p.x, p.y, p.z};
    e.vertex_degree = m.degree(v);
  }
  const std::uint64_t seq = scene_.last_seq() + 1;
  emit(e, out);
  // A refused edit has put its reason on the info screen; keep it there.
  if (scene_.state().info.message_seq == seq) return;
  message(done, kPipeMessageMs, out);
}

void MasterCore::step_pipe_radius(bool up, std::vector<protocol::Command>& out) {
  const float r = up ? pipe_radius_ * options_.radius_step : pipe_radius_ / options_.radius_step;
  pipe_radius_ = std::clamp(r, options_.min_pipe_radius_m, options_.max_pipe_radius_m);
  message("Pipe radius " + centimetres(pipe_radius_), kPipeMessageMs, out);
}

}  // namespace imc::master
