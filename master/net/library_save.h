// One save of the live master into the mesh library (issue 12 item 5): the file is
// written durably first (write_library_file), and only then does the session hear of it:
// the commands to submit (as operator inputs, so a replay of the capture makes them too)
// are MESH_SAVED (the gallery) and "Saved NAME" on the info screen, or, when the write
// failed, only "Save failed: REASON" on the info screen (the gallery stays as it was).
// Not on the replicated path; single-threaded.
#pragma once

#include <string>
#include <vector>

#include "master/master_core.h"
#include "protocol/command.h"

namespace imc::master::net {

struct SaveOutcome {
  bool saved = false;
  std::string path;                         // dir/name
  SavedMesh slot;                           // with saved: the newest load slot
  std::vector<protocol::Command> commands;  // to submit, in order
  std::string log_line;                     // "wrote PATH (N bytes)" or the error's message
};

inline constexpr std::uint32_t kSaveFailedMessageMs = 8000;

[[nodiscard]] SaveOutcome save_to_library(const std::string& dir, const std::string& name,
                                          const SaveRequest& save);

}  // namespace imc::master::net
