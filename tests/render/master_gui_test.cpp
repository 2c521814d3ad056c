// The master GUI's buttons, hotkeys and chat request the right commands: through the
// functions the buttons call, and by clicking the buttons in a headless ImGui frame.
#include "render/master_gui.h"

#include <doctest/doctest.h>
#include <imgui.h>

namespace imc::render {
namespace {

// A headless ImGui context (no GL: frames are built, never drawn).
struct ImGuiFrame {
  ImGuiFrame() {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(1024.0f, 768.0f);
    io.DeltaTime = 1.0f / 60.0f;
    io.IniFilename = nullptr;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    io.KeyMap[ImGuiKey_Enter] = 257;
  }
  ~ImGuiFrame() { ImGui::DestroyContext(); }
  std::vector<GuiCommand> frame(MasterGui& gui, const MasterGuiState& s,
                                std::vector<HotKey> keys = {}) {
    ImGui::NewFrame();
    std::vector<GuiCommand> out = gui.draw(s, keys);
    ImGui::Render();
    return out;
  }
  // Hover, press, release over the label's rectangle; the commands of all frames.
  std::vector<GuiCommand> click(MasterGui& gui, const MasterGuiState& s, const std::string& label) {
    frame(gui, s);
    const auto rect = gui.item_rect(label);
    REQUIRE_MESSAGE(rect.has_value(), label);
    const glm::vec2 c = 0.5f * (rect->first + rect->second);
    ImGuiIO& io = ImGui::GetIO();
    std::vector<GuiCommand> all;
    io.MousePos = ImVec2(c.x, c.y);
    for (bool down : {false, true, false}) {
      io.MouseDown[0] = down;
      for (GuiCommand& g : frame(gui, s)) all.push_back(g);
    }
    return all;
  }
};

}  // namespace

TEST_CASE("menu buttons request the modeller, mesh and quit commands") {
  MasterGui gui;
  const MasterGuiState s;
  CHECK_FALSE(gui.press(GuiButton::modeller, s).has_value());
  CHECK(gui.page() == MenuPage::modeller);
  CHECK(gui.press(GuiButton::pipes, s) == GuiCommand{GuiAction::select_pipes});
  CHECK(gui.page() == MenuPage::main);  // choosing a modeller closes the sub-menu
  gui.press(GuiButton::modeller, s);
  CHECK(gui.press(GuiButton::landscape, s) == GuiCommand{GuiAction::select_landscape});
  gui.press(GuiButton::modeller, s);
  CHECK(gui.press(GuiButton::blob, s) == GuiCommand{GuiAction::select_blob});
  gui.press(GuiButton::modeller, s);
  CHECK_FALSE(gui.press(GuiButton::back, s).has_value());
  CHECK(gui.page() == MenuPage::main);
  CHECK(gui.press(GuiButton::reset_mesh, s) == GuiCommand{GuiAction::reset_mesh});
  CHECK(gui.press(GuiButton::save_mesh, s) == GuiCommand{GuiAction::save_mesh});
  CHECK(gui.press(GuiButton::undo, s) == GuiCommand{GuiAction::undo});
  CHECK(gui.press(GuiButton::redo, s) == GuiCommand{GuiAction::redo});
  CHECK(gui.press(GuiButton::quit, s) == GuiCommand{GuiAction::quit});
}

TEST_CASE("the Colour page: a page of its own; Use colour sends the picker's colour, clamped") {
  MasterGui gui;
  const MasterGuiState s;
  CHECK_FALSE(gui.press(GuiButton::colour, s).has_value());
  CHECK(gui.page() == MenuPage::colour);
  gui.set_picked({0.25f, 1.5f, -0.5f});
  GuiCommand want{GuiAction::set_colour};
  want.colour = {0.25f, 1.0f, 0.0f, 1.0f};
  CHECK(gui.press(GuiButton::use_picked, s) == want);
  CHECK(gui.page() == MenuPage::colour);  // stays open for the next colour
  GuiCommand red{GuiAction::set_colour};
  red.colour = {0.9f, 0.1f, 0.1f, 1.0f};
  CHECK(MasterGui::palette_command(4) == red);
  gui.press(GuiButton::back, s);
  CHECK(gui.page() == MenuPage::main);
}

TEST_CASE("settings toggles request the opposite of the current state") {
  MasterGui gui;
  MasterGuiState s;
  s.muted = false;
  s.info_bar = true;
  s.debug_mesh = false;
  CHECK(gui.press(GuiButton::mute, s) == GuiCommand{GuiAction::set_muted, 1.0f});
  CHECK(gui.press(GuiButton::info_bar, s) == GuiCommand{GuiAction::set_info_bar, 0.0f});
  CHECK(gui.press(GuiButton::debug_mesh, s) == GuiCommand{GuiAction::set_debug_mesh, 1.0f});
  s.muted = true;
  CHECK(gui.press(GuiButton::mute, s) == GuiCommand{GuiAction::set_muted, 0.0f});
}

TEST_CASE("hotkeys: quit, screenshot, sound, debug mesh, chat and escape") {
  MasterGui gui;
  MasterGuiState s;
  CHECK(gui.hotkey(HotKey::quit, s) == GuiCommand{GuiAction::quit});
  CHECK(gui.hotkey(HotKey::screenshot, s) == GuiCommand{GuiAction::screenshot});
  CHECK(gui.hotkey(HotKey::toggle_sound, s) == GuiCommand{GuiAction::set_muted, 1.0f});
  CHECK(gui.hotkey(HotKey::toggle_debug_mesh, s) == GuiCommand{GuiAction::set_debug_mesh, 1.0f});
  CHECK(gui.hotkey(HotKey::undo, s) == GuiCommand{GuiAction::undo});  // Ctrl+Z
  CHECK(gui.hotkey(HotKey::redo, s) == GuiCommand{GuiAction::redo});  // Ctrl+Y
  gui.press(GuiButton::settings, s);
  gui.hotkey(HotKey::escape, s);
  CHECK(gui.page() == MenuPage::main);
}

TEST_CASE("chat: t opens, Enter sends and clears, Escape hides and keeps the text") {
  MasterGui gui;
  const MasterGuiState s;
  gui.hotkey(HotKey::open_chat, s);
  CHECK(gui.chat_open());
  gui.set_chat_text("hello DAVE");
  gui.hotkey(HotKey::escape, s);
  CHECK_FALSE(gui.chat_open());
  CHECK(gui.chat_text() == "hello DAVE");
  gui.hotkey(HotKey::open_chat, s);
  CHECK(gui.submit_chat() == GuiCommand{GuiAction::send_chat, 0.0f, "hello DAVE"});
  CHECK(gui.chat_text().empty());
  CHECK_FALSE(gui.chat_open());
  CHECK_FALSE(gui.submit_chat().has_value());  // nothing to send
}

TEST_CASE("info bar alarms and replica lights") {
  MasterGuiState s;
  s.history = {{10, 5, 0.5f, 60}};
  CHECK_FALSE(load_alarm(s));
  CHECK_FALSE(fps_alarm(s));
  s.history.push_back({10, 5, 1.2f, 24});
  CHECK(load_alarm(s));
  CHECK(fps_alarm(s));
  CHECK(light_color(ReplicaLight::online).g > 0.7f);
  CHECK(light_color(ReplicaLight::failed).r > 0.7f);
  CHECK(light_color(ReplicaLight::inactive).r == light_color(ReplicaLight::inactive).g);
}

TEST_CASE("clicking through the ImGui menu: Modeller, then Pipes") {
  ImGuiFrame imgui;
  MasterGui gui;
  MasterGuiState s;
  s.replicas = {ReplicaLight::online, ReplicaLight::failed};
  CHECK(imgui.click(gui, s, "Modeller").empty());
  CHECK(gui.page() == MenuPage::modeller);
  const std::vector<GuiCommand> got = imgui.click(gui, s, "Pipes");
  REQUIRE(got.size() == 1);
  CHECK(got[0] == GuiCommand{GuiAction::select_pipes});
  // The info bar drew one light per replica.
  CHECK(gui.item_rect("replica 1").has_value());
  CHECK_FALSE(gui.item_rect("replica 2").has_value());
}

TEST_CASE("clicking Colour, then a swatch, then Use colour in ImGui") {
  ImGuiFrame imgui;
  MasterGui gui;
  const MasterGuiState s;
  CHECK(imgui.click(gui, s, "Colour").empty());
  CHECK(gui.page() == MenuPage::colour);
  const std::vector<GuiCommand> blue = imgui.click(gui, s, "colour blue");
  REQUIRE(blue.size() == 1);
  CHECK(blue[0] == MasterGui::palette_command(10));
  CHECK(gui.item_rect("colour white").has_value());  // all sixteen drawn
  CHECK(gui.item_rect("Picker").has_value());
  gui.set_picked({0.5f, 0.25f, 0.125f});
  const std::vector<GuiCommand> picked = imgui.click(gui, s, "Use colour");
  REQUIRE(picked.size() == 1);
  CHECK(picked[0].colour == std::array<float, 4>{0.5f, 0.25f, 0.125f, 1.0f});
}

TEST_CASE("clicking Settings then Mute in ImGui requests mute; hotkeys pass through draw") {
  ImGuiFrame imgui;
  MasterGui gui;
  MasterGuiState s;
  imgui.click(gui, s, "Settings");
  const std::vector<GuiCommand> got = imgui.click(gui, s, "Mute");
  REQUIRE(got.size() == 1);
  CHECK(got[0] == GuiCommand{GuiAction::set_muted, 1.0f});
  const std::vector<GuiCommand> keys = imgui.frame(gui, s, {HotKey::screenshot, HotKey::quit});
  REQUIRE(keys.size() == 2);
  CHECK(keys[0].action == GuiAction::screenshot);
  CHECK(keys[1].action == GuiAction::quit);
  s.info_bar = false;
  imgui.frame(gui, s);
  CHECK_FALSE(gui.item_rect("replica 0").has_value());
}

TEST_CASE("clicking Library then a mesh in ImGui requests that load slot") {
  ImGuiFrame imgui;
  MasterGui gui;
  MasterGuiState s;
  s.library = {"imc-20261217-080102-blob.ply", "scan.ply"};
  CHECK(imgui.click(gui, s, "Library").empty());
  CHECK(gui.page() == MenuPage::library);
  const std::vector<GuiCommand> got = imgui.click(gui, s, "scan.ply");
  REQUIRE(got.size() == 1);
  CHECK(got[0] == GuiCommand{GuiAction::load_mesh, 1.0f});
  // Save at reduced quality: the page's percentage, 25 % unless moved (5..95).
  const std::vector<GuiCommand> reduced = imgui.click(gui, s, "Save at 25 %");
  REQUIRE(reduced.size() == 1);
  CHECK(reduced[0] == GuiCommand{GuiAction::save_reduced, 0.25f});
  gui.set_reduced_percent(200);
  CHECK(gui.press(GuiButton::save_reduced, s) == GuiCommand{GuiAction::save_reduced, 0.95f});
  CHECK(gui.press(GuiButton::back, s) == std::nullopt);
  CHECK(gui.page() == MenuPage::main);
}

}  // namespace imc::render
