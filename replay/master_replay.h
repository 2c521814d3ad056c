// Drives the master's input-to-command logic (master::MasterCore) from a capture, as
// imc-master would from its live inputs: each tracking reply is parsed and assembled
// into an InputFrame with the event's capture time, joystick events update the real
// joystick's buttons, timeouts produce no frame (the master holds the last pose).
// Pure and deterministic: the same capture gives the same command log on every build.
// Single-threaded; the MasterCore it owns applies each command to its own Scene.
#pragma once

#include <cstdint>
#include <vector>

#include "master/input_frame.h"
#include "master/master_core.h"
#include "replay/capture.h"

namespace imc::replay {

[[nodiscard]] master::MasterOptions master_options_for(const CaptureInfo& info);

class MasterReplay {
 public:
  explicit MasterReplay(const CaptureInfo& info);
  // The master's start commands (quality, default landscape, radius, welcome).
  std::vector<protocol::Command> start();
  // The commands one event causes (already applied to the master's Scene and logged).
  std::vector<protocol::Command> feed(const InputEvent& event);
  // SERVER_SHUTDOWN after the last command, as a master that exits sends it.
  std::vector<protocol::Command> finish();

  [[nodiscard]] const master::MasterCore& core() const { return core_; }
  [[nodiscard]] std::uint64_t malformed_replies() const { return malformed_; }

 private:
  master::MasterCore core_;
  master::InputAssembler assembler_;
  master::JoystickSample joystick_;
  bool has_joystick_ = false;
  std::uint64_t malformed_ = 0;
};

// The whole capture through the master; the initial scene must be the default one
// (MasterCore starts from it). Returns the finished MasterReplay's log via `out`.
struct MasterRun {
  std::vector<master::LogEntry> log;
  std::uint64_t malformed_replies = 0;
  std::uint64_t final_hash = 0;
};
[[nodiscard]] Result<MasterRun> run_master(const Capture& capture);

}  // namespace imc::replay
