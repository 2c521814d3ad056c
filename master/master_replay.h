// Drives the master's input-to-command logic (MasterCore) from a capture, as
// imc-master would from its live inputs: each tracking reply is parsed and assembled
// into an InputFrame with the event's capture time, joystick events update the real
// joystick's buttons, timeouts produce no frame (the master holds the last pose),
// operator events (the GUI's tools and commands) go to MasterCore::use_tool / submit
// at their place in the event sequence, and saved meshes come back as load slots named from the
// session's start plus the capture time (as imc-master names them). Pure and deterministic: the
// same capture gives the same command log on every build. Single-threaded; the MasterCore it owns
// applies each command to its own Scene.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "master/input_frame.h"
#include "master/master_core.h"
#include "record/capture.h"
#include "record/civil_time.h"

namespace imc::master {

[[nodiscard]] MasterOptions master_options_for(const record::CaptureInfo& info);
// The input settings of `o` into `info` (version 4 fields), as imc-master records them.
void record_input_settings(const MasterOptions& o, record::CaptureInfo& info);

class MasterReplay {
 public:
  explicit MasterReplay(const record::CaptureInfo& info);
  // The master's start commands (quality, default landscape, radius, welcome).
  std::vector<protocol::Command> start();
  // The commands one event causes (already applied to the master's Scene and logged).
  std::vector<protocol::Command> feed(const record::InputEvent& event);
  // SERVER_SHUTDOWN after the last command, as a master that exits sends it.
  std::vector<protocol::Command> finish();

  [[nodiscard]] const MasterCore& core() const { return core_; }
  [[nodiscard]] std::uint64_t malformed_replies() const { return malformed_; }
  // Operator commands the master's Scene refused (imc-master logs and drops them too).
  [[nodiscard]] std::uint64_t refused_operator_commands() const { return refused_; }
  // The saves offered as load slots so far, newest first (imc-replay render's gallery).
  [[nodiscard]] const std::vector<SavedMesh>& recent_saves() const { return saves_; }

 private:
  std::vector<protocol::Command> feed_input(const record::InputEvent& event);
  void take_saves(std::uint64_t time_us);

  record::CivilTime start_;
  MasterCore core_;
  std::vector<SavedMesh> saves_;  // newest first, at most five
  InputAssembler assembler_;
  JoystickSample joystick_;
  bool has_joystick_ = false;
  std::uint64_t malformed_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t last_frame_us_ = 0;  // capture time of the last reply that made a frame
};

// The whole capture through the master; the initial scene must be the default one
// (MasterCore starts from it). Returns the finished MasterReplay's log via `out`.
struct MasterRun {
  std::vector<record::LogEntry> log;
  std::uint64_t malformed_replies = 0;
  std::uint64_t final_hash = 0;  // the Scene's content hash (the `final` line, no history)
  replica::Scene scene;          // the master's final Scene
};
[[nodiscard]] base::Result<MasterRun> run_master(const record::Capture& capture);

}  // namespace imc::master
