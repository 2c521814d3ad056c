#include "master/master_replay.h"

#include "protocol/tracking.h"

namespace imc::master {

MasterOptions master_options_for(const record::CaptureInfo& info) {
  MasterOptions o;
  o.quality_edge_length_m = info.quality_edge_length_m;
  o.await_button = info.await_button;
  o.input_filter.enabled = info.input_filter;
  o.input_filter.min_cutoff_hz = info.filter_min_cutoff_hz;
  o.input_filter.beta_s_per_m = info.filter_beta_s_per_m;
  o.input_filter.d_cutoff_hz = info.filter_d_cutoff_hz;
  o.input_filter.speed_floor_m_per_s = info.filter_speed_floor_m_per_s;
  o.surface_cursor = info.surface_cursor;
  o.tool_selection = info.tool_selection == 1 ? ToolSelection::point : ToolSelection::touch;
  o.landscape_cover_min = info.landscape_cover_min;
  o.scene_mode = info.scene_mode;
  o.cursor_mode = info.cursor_mode == 1 ? CursorMode::joystick_rotation : CursorMode::eye_line;
  o.gallery_after_write = info.gallery_after_write;
  o.help_images = info.help_images;
  o.load_as_saved = info.load_as_saved;
  o.pipe_edit = info.pipe_edit;
  o.pipe_radius_m = info.pipe_radius_m;
  return o;
}

void record_input_settings(const MasterOptions& o, record::CaptureInfo& info) {
  info.input_filter = o.input_filter.enabled;
  info.filter_min_cutoff_hz = o.input_filter.min_cutoff_hz;
  info.filter_beta_s_per_m = o.input_filter.beta_s_per_m;
  info.filter_d_cutoff_hz = o.input_filter.d_cutoff_hz;
  info.filter_speed_floor_m_per_s = o.input_filter.speed_floor_m_per_s;
  info.surface_cursor = o.surface_cursor;
  info.tool_selection = o.tool_selection == ToolSelection::point ? 1 : 0;
  info.cursor_mode = o.cursor_mode == CursorMode::joystick_rotation ? 1 : 0;
  info.landscape_cover_min = o.landscape_cover_min;
  info.gallery_after_write = o.gallery_after_write;
  info.scene_mode = o.scene_mode;
  info.help_images = o.help_images;
  info.load_as_saved = o.load_as_saved;
  info.pipe_edit = o.pipe_edit;
  info.pipe_radius_m = o.pipe_radius_m;
}

MasterReplay::MasterReplay(const record::CaptureInfo& info)
    : start_(record::session_start_of(info)), core_(master_options_for(info)) {}

std::vector<protocol::Command> MasterReplay::start() {
  return core_.start();
}

std::vector<protocol::Command> MasterReplay::feed(const record::InputEvent& event) {
  std::vector<protocol::Command> out = feed_input(event);
  take_saves(last_frame_us_);
  return out;
}

// Saves come back as the newest load slot, as imc-master offers the files it wrote,
// named as imc-master names them: the session's start plus the time of the last input
// frame (for a frame's own saves its capture time; for an operator's save from the GUI
// the frame before it, as imc-master stamps it).
void MasterReplay::take_saves(std::uint64_t time_us) {
  // With the mesh library the slots are the capture's library_mesh events (the files
  // the live master read or wrote); its save requests went to the disk, not here.
  if (core_.options().gallery_after_write) {
    (void)core_.take_save_requests();
    return;
  }
  for (SaveRequest& r : core_.take_save_requests()) {
    SavedMesh saved;
    saved.name = save_file_name(record::civil_plus(start_, time_us), r.tool);
    saved.format = protocol::MeshFormat::ply;
    saved.bytes.assign(r.ply_bytes.begin(), r.ply_bytes.end());
    saves_.insert(saves_.begin(), std::move(saved));
    if (saves_.size() > 5) saves_.resize(5);
    core_.set_recent_saves(saves_);
  }
}

std::vector<protocol::Command> MasterReplay::feed_input(const record::InputEvent& event) {
  switch (event.kind) {
    case record::EventKind::tracking_reply: {
      const auto parsed = protocol::parse_reply(event.reply);
      if (!parsed.ok()) {
        ++malformed_;  // DESIGN.md §6: logged and dropped, the last good pose is kept
        return {};
      }
      last_frame_us_ = event.time_us;
      return core_.on_input(assembler_.from_tracking(parsed.value(), event.time_us));
    }
    case record::EventKind::operator_tool:
      return core_.use_tool(static_cast<room::ToolId>(event.tool));  // out of range: nothing
    case record::EventKind::operator_command: {
      auto done = core_.submit(event.command);
      if (!done) {
        ++refused_;  // imc-master logs and drops it the same way
        return {};
      }
      return {std::move(done.value())};
    }
    case record::EventKind::library_mesh: {
      const auto& load = std::get<protocol::LoadMesh>(event.command);
      saves_.insert(saves_.begin(), SavedMesh{load.name, load.format, load.bytes});
      if (saves_.size() > 5) saves_.resize(5);
      core_.set_recent_saves(saves_);
      return {};
    }
    case record::EventKind::tracking_timeout:
      return {};
    case record::EventKind::joystick: {
      Buttons& b = joystick_.buttons;
      const bool pressed = event.joystick.value >= 0.5f;
      switch (event.joystick.button) {
        case 1:
          b.trigger = event.joystick.value;
          break;
        case 2:
          b.pull_out = pressed;
          break;
        case 3:
          b.cursor_up = pressed;
          break;
        case 4:
          b.push_in = pressed;
          break;
        case 5:
          b.cursor_down = pressed;
          break;
        default:
          return {};
      }
      has_joystick_ = true;
      assembler_.set_joystick(joystick_);
      return {};
    }
  }
  return {};
}

std::vector<protocol::Command> MasterReplay::finish() {
  auto shutdown = core_.submit(protocol::ServerShutdown{});
  if (!shutdown) return {};
  return {shutdown.value()};
}

base::Result<MasterRun> run_master(const record::Capture& capture) {
  if (!capture.initial_scene.empty()) {
    return base::Error{base::ErrorKind::bad_value,
                       "capture",
                       {},
                       "initial scene",
                       "the default start scene (empty)",
                       std::to_string(capture.initial_scene.size()) + " bytes"};
  }
  MasterReplay m(capture.info);
  (void)m.start();
  for (const record::InputEvent& e : capture.events) (void)m.feed(e);
  (void)m.finish();
  MasterRun run;
  const auto& entries = m.core().log().entries;
  run.log.assign(entries.begin(), entries.end());
  run.malformed_replies = m.malformed_replies();
  run.final_hash = m.core().scene().content_hash();
  run.scene = m.core().scene();
  return run;
}

}  // namespace imc::master
