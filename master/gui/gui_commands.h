// What each master GUI command (render/master_gui GuiCommand) does in the master
// (docs/render.md "How the programs use it"): modeller, undo/redo and reset/save go
// through the same tool path as pointing at the tool model (MasterCore::use_tool), debug mesh and
// chat become replicated commands (TOGGLE_DEBUG_MESH, an INFO_MESSAGE in the chat
// colour), volume/mute/info bar/screenshot/quit stay in the program. A pure function of
// the command and the Scene, so tests check the mapping without a window.
// Not on the replicated path (its commands enter it through MasterCore::submit).
#pragma once

#include <optional>
#include <vector>

#include "master/tool_selection.h"
#include "protocol/command.h"
#include "render/master_gui.h"
#include "replica/scene.h"

namespace imc::master::gui {

inline constexpr std::uint32_t kChatDurationMs = 8000;

struct GuiEffects {
  std::vector<room::ToolId> tools;          // MasterCore::use_tool, in order
  std::vector<protocol::Command> commands;  // MasterCore::submit, in order
  std::optional<float> volume;              // Audio::set_volume
  std::optional<bool> muted;                // Audio::set_muted
  std::optional<bool> info_bar;
  std::optional<float> save_reduced;  // MasterCore::save_reduced, the fraction kept
  bool screenshot = false;            // of the scene, without the GUI
  bool quit = false;
};

// Adds the effect of `command` (read against the master's Scene) to `effects`.
void map_gui_command(const render::GuiCommand& command, const replica::Scene& scene,
                     GuiEffects& effects);

}  // namespace imc::master::gui
