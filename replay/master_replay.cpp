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
