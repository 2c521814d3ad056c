#include "replay/master_replay.h"

#include "protocol/tracking.h"

namespace imc::replay {

master::MasterOptions master_options_for(const CaptureInfo& info) {
  master::MasterOptions o;
  o.quality_edge_length_m = info.quality_edge_length_m;
  return o;
}

MasterReplay::MasterReplay(const CaptureInfo& info) : core_(master_options_for(info)) {}

std::vector<protocol::Command> MasterReplay::start() { return core_.start(); }

std::vector<protocol::Command> MasterReplay::feed(const InputEvent& event) {
  std::vector<protocol::Command> out = feed_input(event);
  take_saves(event.time_us);
  return out;
}

// Saves come back as the newest load slot, as imc-master offers the files it wrote.
// Their names use the capture time on a fixed date, so a replay names them the same
// on every run (kReplayDate).
void MasterReplay::take_saves(std::uint64_t time_us) {
  for (master::SaveRequest& r : core_.take_save_requests()) {
    const std::uint64_t s = time_us / 1000000;
    master::CivilTime when = kReplayDate;
    when.hour = static_cast<int>(s / 3600 % 24);
    when.minute = static_cast<int>(s / 60 % 60);
    when.second = static_cast<int>(s % 60);
    master::SavedMesh saved;
    saved.name = master::save_file_name(when, r.tool);
    saved.format = protocol::MeshFormat::ply;
    saved.bytes.assign(r.ply_bytes.begin(), r.ply_bytes.end());
    saves_.insert(saves_.begin(), std::move(saved));
    if (saves_.size() > 5) saves_.resize(5);
    core_.set_recent_saves(saves_);
  }
}

std::vector<protocol::Command> MasterReplay::feed_input(const InputEvent& event) {
  switch (event.kind) {
    case EventKind::tracking_reply: {
      const auto parsed = protocol::parse_reply(event.reply);
      if (!parsed.ok()) {
        ++malformed_;  // DESIGN.md §6: logged and dropped, the last good pose is kept
        return {};
      }
      return core_.on_input(assembler_.from_tracking(*parsed.value, event.time_us));
    }
    case EventKind::tracking_timeout:
      return {};
    case EventKind::joystick: {
      master::Buttons& b = joystick_.buttons;
      const bool pressed = event.joystick.value >= 0.5f;
      switch (event.joystick.button) {
        case 1: b.trigger = event.joystick.value; break;
        case 2: b.pull_out = pressed; break;
        case 3: b.cursor_up = pressed; break;
        case 4: b.push_in = pressed; break;
        case 5: b.cursor_down = pressed; break;
        default: return {};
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

Result<MasterRun> run_master(const Capture& capture) {
  if (!capture.initial_scene.empty()) {
    return protocol::Error{protocol::ErrorKind::bad_value, "capture", 0, "initial scene",
                           "the default start scene (empty)",
                           std::to_string(capture.initial_scene.size()) + " bytes"};
  }
  MasterReplay m(capture.info);
  (void)m.start();
  for (const InputEvent& e : capture.events) (void)m.feed(e);
  (void)m.finish();
  MasterRun run;
  const auto entries = m.core().log().entries();
  run.log.assign(entries.begin(), entries.end());
  run.malformed_replies = m.malformed_replies();
  run.final_hash = m.core().scene().hash();
  return run;
}

}  // namespace imc::replay
