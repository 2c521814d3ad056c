// Every master GUI command's effect in the master (master/gui/gui_commands.h), and the
// commands it makes going through MasterCore like the tool models do.
#include "master/gui/gui_commands.h"

#include <doctest/doctest.h>

#include "master/gui/master_window.h"
#include "master/master_core.h"
#include "room/palette.h"

namespace imc::master::gui {

using render::GuiAction;
using render::GuiCommand;

TEST_CASE("GUI commands: menu entries go through the tools, settings stay in the program") {
  const replica::Scene scene;
  GuiEffects e;
  for (GuiAction a :
       {GuiAction::select_pipes, GuiAction::select_landscape, GuiAction::select_blob,
        GuiAction::reset_mesh, GuiAction::save_mesh, GuiAction::undo, GuiAction::redo})
    map_gui_command(GuiCommand{a}, scene, e);
  CHECK(e.tools == std::vector<room::ToolId>{room::ToolId::pipes, room::ToolId::landscape,
                                             room::ToolId::blob_sphere, room::ToolId::reset,
                                             room::ToolId::save, room::ToolId::undo,
                                             room::ToolId::redo});
  CHECK(e.commands.empty());
  map_gui_command(GuiCommand{GuiAction::set_volume, 0.25f}, scene, e);
  map_gui_command(GuiCommand{GuiAction::set_muted, 1.0f}, scene, e);
  map_gui_command(GuiCommand{GuiAction::set_info_bar, 0.0f}, scene, e);
  CHECK(e.volume == std::optional<float>(0.25f));
  CHECK(e.muted == std::optional<bool>(true));
  CHECK(e.info_bar == std::optional<bool>(false));
  CHECK_FALSE(e.screenshot);
  CHECK_FALSE(e.quit);
  map_gui_command(GuiCommand{GuiAction::screenshot}, scene, e);
  map_gui_command(GuiCommand{GuiAction::quit}, scene, e);
  CHECK(e.screenshot);
  CHECK(e.quit);
  CHECK(e.commands.empty());
}

TEST_CASE("GUI commands: Library > a mesh is the load tool of its slot") {
  const replica::Scene scene;
  GuiEffects e;
  map_gui_command(GuiCommand{GuiAction::load_mesh, 0.0f}, scene, e);
  map_gui_command(GuiCommand{GuiAction::load_mesh, 4.0f}, scene, e);
  map_gui_command(GuiCommand{GuiAction::load_mesh, 5.0f}, scene, e);  // no such slot
  CHECK(e.tools == std::vector<room::ToolId>{room::ToolId::load_0, static_cast<room::ToolId>(23)});
  CHECK(e.commands.empty());
  // Library > Save at N %: the program's reduced save, a fraction strictly inside (0, 1).
  map_gui_command(GuiCommand{GuiAction::save_reduced, 1.5f}, scene, e);
  CHECK_FALSE(e.save_reduced.has_value());
  map_gui_command(GuiCommand{GuiAction::save_reduced, 0.25f}, scene, e);
  CHECK(e.save_reduced == 0.25f);
}

TEST_CASE(
    "GUI commands: debug mesh toggles the Scene's flag only when it differs; chat is an info "
    "line") {
  replica::Scene scene;
  GuiEffects e;
  map_gui_command(GuiCommand{GuiAction::set_debug_mesh, 0.0f}, scene, e);
  CHECK(e.commands.empty());  // already off
  map_gui_command(GuiCommand{GuiAction::set_debug_mesh, 1.0f}, scene, e);
  map_gui_command(GuiCommand{GuiAction::set_debug_mesh, 1.0f}, scene,
                  e);  // the first toggle counts
  REQUIRE(e.commands.size() == 1);
  CHECK(std::holds_alternative<protocol::ToggleDebugMesh>(e.commands[0]));
  map_gui_command(GuiCommand{GuiAction::send_chat, 0.0f, ""}, scene, e);
  CHECK(e.commands.size() == 1);  // an empty line sends nothing
  map_gui_command(GuiCommand{GuiAction::send_chat, 0.0f, "look left"}, scene, e);
  REQUIRE(e.commands.size() == 2);
  const auto* m = std::get_if<protocol::InfoMessage>(&e.commands[1]);
  REQUIRE(m != nullptr);
  CHECK(m->text == "look left");
  CHECK(m->color[0] == render::kChatColor.r);
  CHECK(m->color[1] == render::kChatColor.g);
  CHECK(m->color[2] == render::kChatColor.b);
  CHECK(m->duration_ms == kChatDurationMs);
}

TEST_CASE("GUI commands: the master applies them like its own (debug flag, chat text, modeller)") {
  MasterCore core;
  (void)core.start();
  GuiEffects e;
  map_gui_command(GuiCommand{GuiAction::set_debug_mesh, 1.0f}, core.scene(), e);
  map_gui_command(GuiCommand{GuiAction::send_chat, 0.0f, "hello DAVE"}, core.scene(), e);
  map_gui_command(GuiCommand{GuiAction::select_pipes}, core.scene(), e);
  const std::uint64_t before = core.last_seq();
  for (auto& c : e.commands) REQUIRE(core.submit(std::move(c)));
  CHECK(core.scene().state().debug_mesh);
  CHECK(core.scene().state().info.text == "hello DAVE");
  CHECK(core.scene().state().info.color[2] == render::kChatColor.b);
  for (room::ToolId id : e.tools) CHECK_FALSE(core.use_tool(id).empty());
  CHECK(core.scene().creation().kind == protocol::ModellerKind::pipes);
  CHECK(core.last_seq() > before + 2);
  // Switching the flag back off from the GUI.
  GuiEffects off;
  map_gui_command(GuiCommand{GuiAction::set_debug_mesh, 0.0f}, core.scene(), off);
  REQUIRE(off.commands.size() == 1);
  REQUIRE(core.submit(std::move(off.commands[0])));
  CHECK_FALSE(core.scene().state().debug_mesh);
}

TEST_CASE("GUI commands: a colour from the Colour page paints, on every instance as SET_COLOR") {
  MasterCore core;
  (void)core.start();
  GuiEffects e;
  GuiCommand pick{GuiAction::set_colour};
  pick.colour = {0.2f, 0.4f, 0.8f, 1.0f};  // off the palette: the picker's
  map_gui_command(pick, core.scene(), e);
  REQUIRE(e.commands.size() == 2);
  CHECK(std::get<protocol::SetColor>(e.commands[0]).color == pick.colour);
  CHECK(std::get<protocol::SetEditMode>(e.commands[1]).mode == protocol::EditMode::paint);
  for (auto& c : e.commands) REQUIRE(core.submit(std::move(c)));
  CHECK(core.scene().state().color == pick.colour);
  CHECK(core.scene().state().edit_mode == protocol::EditMode::paint);
  // The next-colour tool goes on from an off-palette colour at the palette's first entry.
  (void)core.use_tool(room::ToolId::colour_next);
  CHECK(core.scene().state().info.text == "Colour: sand");
  CHECK(render::MasterGui::palette_command(10).colour == room::kPalette[10].rgb);
}

TEST_CASE("master window: the figures logged at exit") {
  MasterWindowStats s;
  CHECK(describe(s, "audio off") ==
        "window: 0 frames, mean 0.00 ms; 0 clicks, 0 chimes (audio off); 0 screenshots, 0 "
        "thumbnails");
  s.frames = 4;
  s.total_frame_ms = 66.9;
  s.clicks = 3;
  s.chimes = 2;
  s.screenshots = 1;
  s.thumbnails = 5;
  CHECK(describe(s, "OpenAL Soft") ==
        "window: 4 frames, mean 16.73 ms; 3 clicks, 2 chimes (OpenAL Soft); 1 screenshots, 5 "
        "thumbnails");
}

}  // namespace imc::master::gui
