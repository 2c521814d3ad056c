#include "master/gui/gui_commands.h"

namespace imc::master::gui {

void map_gui_command(const render::GuiCommand& c, const replica::Scene& scene, GuiEffects& e) {
  using render::GuiAction;
  switch (c.action) {
    case GuiAction::select_pipes:
      e.tools.push_back(room::ToolId::pipes);
      break;
    case GuiAction::select_landscape:
      e.tools.push_back(room::ToolId::landscape);
      break;
    case GuiAction::select_blob:
      e.tools.push_back(room::ToolId::blob_sphere);
      break;
    case GuiAction::reset_mesh:
      e.tools.push_back(room::ToolId::reset);
      break;
    case GuiAction::undo:  // the same tools as on the shelf
      e.tools.push_back(room::ToolId::undo);
      break;
    case GuiAction::redo:
      e.tools.push_back(room::ToolId::redo);
      break;
    case GuiAction::save_mesh:
      e.tools.push_back(room::ToolId::save);
      break;
    case GuiAction::load_mesh:  // Library > a mesh: the load tool of that slot
      if (c.value >= 0.0f && c.value < 5.0f) {
        e.tools.push_back(
            static_cast<room::ToolId>(static_cast<std::uint32_t>(room::ToolId::load_0) +
                                      static_cast<std::uint32_t>(c.value)));
      }
      break;
    case GuiAction::save_reduced:
      if (c.value > 0.0f && c.value < 1.0f) e.save_reduced = c.value;
      break;
    case GuiAction::set_volume:
      e.volume = c.value;
      break;
    case GuiAction::set_muted:
      e.muted = c.value != 0.0f;
      break;
    case GuiAction::set_info_bar:
      e.info_bar = c.value != 0.0f;
      break;
    case GuiAction::set_debug_mesh: {
      // The Scene holds the flag (every view draws it); toggle only when it differs,
      // counting toggles already asked for in this batch.
      bool on = scene.state().debug_mesh;
      for (const auto& q : e.commands)
        if (std::holds_alternative<protocol::ToggleDebugMesh>(q)) on = !on;
      if (on != (c.value != 0.0f)) e.commands.emplace_back(protocol::ToggleDebugMesh{});
      break;
    }
    case GuiAction::send_chat:
      if (!c.text.empty()) {
        protocol::InfoMessage m;
        m.text = c.text;
        m.color = {render::kChatColor.r, render::kChatColor.g, render::kChatColor.b, 1.0f};
        m.duration_ms = kChatDurationMs;
        e.commands.emplace_back(std::move(m));
      }
      break;
    case GuiAction::set_colour:  // what a palette tool does: the colour, then paint mode
      e.commands.emplace_back(protocol::SetColor{.color = c.colour});
      e.commands.emplace_back(protocol::SetEditMode{.mode = protocol::EditMode::paint});
      break;
    case GuiAction::screenshot:
      e.screenshot = true;
      break;
    case GuiAction::quit:
      e.quit = true;
      break;
  }
}

}  // namespace imc::master::gui
