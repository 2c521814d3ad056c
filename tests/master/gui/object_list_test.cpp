// The master GUI's Objects page (master/gui/object_list.h): its rows from the master's
// Scene, and its Select button going out as the grab tool's OBJECT select.
#include "master/gui/object_list.h"

#include <doctest/doctest.h>

#include "master/gui/gui_commands.h"
#include "master/master_core.h"

namespace imc::master::gui {
namespace {

using render::GuiAction;
using render::MasterGuiState;

MasterCore scene_core() {
  MasterOptions o;
  o.scene_mode = true;
  MasterCore core(o);
  (void)core.start();
  return core;
}

TEST_CASE("objects page: one row per object by id, kind, faces, transform, the active one") {
  MasterCore core = scene_core();
  const std::vector<MasterGuiState::ObjectRow> start = object_rows(core.scene());
  REQUIRE(start.size() == 1);
  CHECK(start[0].id == 0);
  CHECK(start[0].active);
  CHECK(start[0].text == "0  landscape  " + std::to_string(core.scene().mesh().face_count()) +
                             " faces  at (0.00, 0.00, 0.00)  rotation (1.00, 0.00, 0.00, 0.00)  "
                             "scale 1.00");
  (void)core.use_tool(room::ToolId::blob_sphere);  // object 1
  (void)core.use_tool(room::ToolId::blob_cube);    // object 2, active
  (void)core.use_tool(room::ToolId::duplicate_object);
  const std::vector<MasterGuiState::ObjectRow> rows = object_rows(core.scene());
  REQUIRE(rows.size() == 4);
  for (std::uint32_t i = 0; i < 4; ++i) CHECK(rows[i].id == i);
  CHECK_FALSE(rows[0].active);
  CHECK(rows[1].text.rfind("1  blob sphere  ", 0) == 0);
  CHECK(rows[2].text.rfind("2  blob cube  ", 0) == 0);
  CHECK(rows[3].active);  // the copy, 0.35 m to the right of the cube
  const protocol::Transform& t = core.scene().objects().active_transform;
  char at[64];
  std::snprintf(at, sizeof at, "at (%.2f, %.2f, %.2f)", double(t.position[0]),
                double(t.position[1]), double(t.position[2]));
  CHECK(rows[3].text.find(at) != std::string::npos);
  CHECK(rows[3].text.find(std::to_string(core.scene().mesh().face_count()) + " faces") !=
        std::string::npos);
  replica::CreationRecord pipes;
  pipes.kind = protocol::ModellerKind::pipes;
  CHECK(object_kind_text(pipes) == "pipes");
  replica::CreationRecord imported;
  imported.kind = protocol::ModellerKind::blob;
  imported.shape = protocol::BlobShape::imported;
  CHECK(object_kind_text(imported) == "blob imported");
}

TEST_CASE("objects page: Select makes an object active through the grab tool's OBJECT select") {
  MasterCore core = scene_core();
  (void)core.use_tool(room::ToolId::blob_sphere);
  (void)core.use_tool(room::ToolId::blob_cone);
  render::MasterGui gui;
  CHECK_FALSE(gui.press(render::GuiButton::objects, MasterGuiState{}).has_value());
  CHECK(gui.page() == render::MenuPage::objects);
  std::vector<MasterGuiState::ObjectRow> rows = object_rows(core.scene());
  REQUIRE(rows.size() == 3);
  CHECK_FALSE(render::MasterGui::select_command(rows[2]).has_value());  // already active
  const auto pick = render::MasterGui::select_command(rows[1]);
  REQUIRE(pick.has_value());
  CHECK(pick->action == GuiAction::select_object);
  CHECK(pick->object_id == 1);
  GuiEffects e;
  map_gui_command(*pick, core.scene(), e);
  REQUIRE(e.commands.size() == 1);
  const auto& select = std::get<protocol::ObjectCommand>(e.commands[0]);
  CHECK(select.op == protocol::ObjectOp::select);
  CHECK(select.object_id == 1);
  REQUIRE(core.submit(e.commands[0]).ok());
  rows = object_rows(core.scene());
  CHECK(rows[1].active);
  CHECK_FALSE(rows[2].active);
  CHECK(core.scene().creation().shape == protocol::BlobShape::sphere);
  // The active object and an id the scene does not have make no command.
  GuiEffects none;
  map_gui_command(*pick, core.scene(), none);
  render::GuiCommand missing{GuiAction::select_object};
  missing.object_id = 9;
  map_gui_command(missing, core.scene(), none);
  CHECK(none.commands.empty());
  // Every instance applying the log ends with the same objects.
  replica::Scene replica;
  for (const auto& entry : core.log().entries) REQUIRE(replica.apply(entry.command).ok());
  CHECK(replica.hash() == core.scene().hash());
  CHECK(object_rows(replica) == rows);
}

}  // namespace
}  // namespace imc::master::gui
