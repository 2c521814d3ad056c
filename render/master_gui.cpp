#include "render/master_gui.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <string>

#include <imgui.h>

#include "room/palette.h"

namespace imc::render {

namespace {
constexpr std::size_t kChatMax = 200;
}

bool load_alarm(const MasterGuiState& s) {
  return !s.history.empty() && s.history.back().load > s.load_threshold;
}
bool fps_alarm(const MasterGuiState& s) {
  return !s.history.empty() && s.history.back().fps < s.fps_threshold;
}

glm::vec4 light_color(ReplicaLight l) {
  switch (l) {
    case ReplicaLight::online:
      return {0.1f, 0.8f, 0.2f, 1.0f};
    case ReplicaLight::failed:
      return {0.9f, 0.1f, 0.1f, 1.0f};
    case ReplicaLight::inactive:
      break;
  }
  return {0.5f, 0.5f, 0.5f, 1.0f};
}

std::optional<GuiCommand> MasterGui::press(GuiButton b, const MasterGuiState& s) {
  switch (b) {
    case GuiButton::modeller:
      page_ = MenuPage::modeller;
      return std::nullopt;
    case GuiButton::settings:
      page_ = MenuPage::settings;
      return std::nullopt;
    case GuiButton::back:
      page_ = MenuPage::main;
      return std::nullopt;
    case GuiButton::pipes:
      page_ = MenuPage::main;
      return GuiCommand{GuiAction::select_pipes};
    case GuiButton::landscape:
      page_ = MenuPage::main;
      return GuiCommand{GuiAction::select_landscape};
    case GuiButton::blob:
      page_ = MenuPage::main;
      return GuiCommand{GuiAction::select_blob};
    case GuiButton::reset_mesh:
      return GuiCommand{GuiAction::reset_mesh};
    case GuiButton::save_mesh:
      return GuiCommand{GuiAction::save_mesh};
    case GuiButton::save_reduced:
      return GuiCommand{GuiAction::save_reduced, static_cast<float>(reduced_percent_) / 100.0f};
    case GuiButton::quit:
      return GuiCommand{GuiAction::quit};
    case GuiButton::mute:
      return GuiCommand{GuiAction::set_muted, s.muted ? 0.0f : 1.0f};
    case GuiButton::info_bar:
      return GuiCommand{GuiAction::set_info_bar, s.info_bar ? 0.0f : 1.0f};
    case GuiButton::debug_mesh:
      return GuiCommand{GuiAction::set_debug_mesh, s.debug_mesh ? 0.0f : 1.0f};
    case GuiButton::chat_clear:
      chat_.clear();
      return std::nullopt;
    case GuiButton::undo:
      return GuiCommand{GuiAction::undo};
    case GuiButton::redo:
      return GuiCommand{GuiAction::redo};
    case GuiButton::colour:
      page_ = MenuPage::colour;
      return std::nullopt;
    case GuiButton::use_picked: {
      GuiCommand c{GuiAction::set_colour};
      c.colour = {std::clamp(picked_[0], 0.0f, 1.0f), std::clamp(picked_[1], 0.0f, 1.0f),
                  std::clamp(picked_[2], 0.0f, 1.0f), 1.0f};
      return c;
    }
    case GuiButton::library:
      page_ = MenuPage::library;
      return std::nullopt;
  }
  return std::nullopt;
}

GuiCommand MasterGui::palette_command(std::size_t index) {
  GuiCommand c{GuiAction::set_colour};
  c.colour = room::kPalette[index % room::kPalette.size()].rgb;
  return c;
}

// The sixteen swatches of the palette (4 x 4, each sends its colour) and a free picker
// whose colour goes out only on "Use colour", so dragging it sends nothing.
void MasterGui::draw_colour_page(const MasterGuiState& s, std::vector<GuiCommand>& out) {
  for (std::size_t i = 0; i < room::kPalette.size(); ++i) {
    const room::PaletteColour& p = room::kPalette[i];
    const std::string label = "colour " + std::string(p.name);
    ImGui::PushID(static_cast<int>(i));
    if (i % 4 != 0) ImGui::SameLine();
    const bool clicked =
        ImGui::ColorButton(label.c_str(), ImVec4(p.rgb[0], p.rgb[1], p.rgb[2], 1.0f),
                           ImGuiColorEditFlags_NoAlpha, ImVec2(34.0f, 34.0f));
    remember(label);
    ImGui::PopID();
    if (clicked) out.push_back(palette_command(i));
  }
  ImGui::SetNextItemWidth(160.0f);
  ImGui::ColorPicker3("Picker", picked_.data(),
                      ImGuiColorEditFlags_NoSidePreview | ImGuiColorEditFlags_NoSmallPreview);
  remember("Picker");
  button("Use colour", GuiButton::use_picked, s, out);
  button("Back", GuiButton::back, s, out);
}

std::optional<GuiCommand> MasterGui::hotkey(HotKey k, const MasterGuiState& s) {
  switch (k) {
    case HotKey::quit:
      return GuiCommand{GuiAction::quit};
    case HotKey::screenshot:
      return GuiCommand{GuiAction::screenshot};
    case HotKey::toggle_sound:
      return press(GuiButton::mute, s);
    case HotKey::toggle_debug_mesh:
      return press(GuiButton::debug_mesh, s);
    case HotKey::open_chat:
      if (!chat_open_) focus_chat_ = true;
      chat_open_ = true;
      return std::nullopt;
    case HotKey::undo:
      return press(GuiButton::undo, s);
    case HotKey::redo:
      return press(GuiButton::redo, s);
    case HotKey::escape:
      // Escape hides the chat and keeps its text; otherwise it leaves a sub-menu.
      if (chat_open_)
        chat_open_ = false;
      else
        page_ = MenuPage::main;
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<GuiCommand> MasterGui::submit_chat() {
  std::string text = chat_;
  chat_.clear();
  chat_open_ = false;
  if (text.empty()) return std::nullopt;
  return GuiCommand{GuiAction::send_chat, 0.0f, std::move(text)};
}

std::optional<std::pair<glm::vec2, glm::vec2>> MasterGui::item_rect(
    const std::string& label) const {
  auto it = rects_.find(label);
  if (it == rects_.end()) return std::nullopt;
  return it->second;
}

void MasterGui::remember(const std::string& label) {
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  rects_[label] = {glm::vec2(lo.x, lo.y), glm::vec2(hi.x, hi.y)};
}

bool MasterGui::button(const char* label, GuiButton b, const MasterGuiState& s,
                       std::vector<GuiCommand>& out) {
  const bool clicked = ImGui::Button(label, ImVec2(160.0f, 0.0f));
  remember(label);
  if (clicked) {
    if (auto c = press(b, s)) out.push_back(*c);
  }
  return clicked;
}

void MasterGui::draw_menu(const MasterGuiState& s, std::vector<GuiCommand>& out) {
  ImGui::SetNextWindowPos(ImVec2(10.0f, 10.0f), ImGuiCond_Always);
  ImGui::Begin("Menu", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  switch (page_) {
    case MenuPage::main:
      button("Modeller", GuiButton::modeller, s, out);
      button("Colour", GuiButton::colour, s, out);
      button("Undo", GuiButton::undo, s, out);
      button("Redo", GuiButton::redo, s, out);
      button("Reset Mesh", GuiButton::reset_mesh, s, out);
      button("Save Mesh", GuiButton::save_mesh, s, out);
      button("Library", GuiButton::library, s, out);
      button("Settings", GuiButton::settings, s, out);
      button("Quit", GuiButton::quit, s, out);
      break;
    case MenuPage::modeller:
      button("Pipes", GuiButton::pipes, s, out);
      button("Landscape", GuiButton::landscape, s, out);
      button("Blob", GuiButton::blob, s, out);
      button("Back", GuiButton::back, s, out);
      break;
    case MenuPage::library:
      // The load slots: a click loads that mesh on every replica (the load tool's path).
      if (s.library.empty()) ImGui::TextUnformatted("(the mesh library is empty)");
      for (std::size_t i = 0; i < s.library.size(); ++i) {
        const std::string label = s.library[i] + "##library" + std::to_string(i);
        const bool clicked = ImGui::Button(label.c_str(), ImVec2(320.0f, 0.0f));
        remember(s.library[i]);
        if (clicked) out.push_back(GuiCommand{GuiAction::load_mesh, static_cast<float>(i)});
      }
      // Save at reduced quality (mesh/simplify, colours kept): the active object with
      // this share of its faces, as a new library file.
      ImGui::SetNextItemWidth(160.0f);
      ImGui::SliderInt("Faces kept", &reduced_percent_, 5, 95, "%d %%");
      remember("Faces kept");
      button(("Save at " + std::to_string(reduced_percent_) + " %").c_str(),
             GuiButton::save_reduced, s, out);
      button("Back", GuiButton::back, s, out);
      break;
    case MenuPage::settings: {
      float volume = s.volume;
      ImGui::SetNextItemWidth(160.0f);
      if (ImGui::SliderFloat("Volume", &volume, 0.0f, 1.0f, "%.2f")) {
        out.push_back({GuiAction::set_volume, std::clamp(volume, 0.0f, 1.0f)});
      }
      remember("Volume");
      button(s.muted ? "Unmute" : "Mute", GuiButton::mute, s, out);
      button(s.info_bar ? "Hide Info Bar" : "Show Info Bar", GuiButton::info_bar, s, out);
      button(s.debug_mesh ? "Normal Mesh" : "Debug Mesh", GuiButton::debug_mesh, s, out);
      button("Back", GuiButton::back, s, out);
      break;
    }
    case MenuPage::colour:
      draw_colour_page(s, out);
      break;
  }
  ImGui::End();
}

void MasterGui::draw_chat(std::vector<GuiCommand>& out) {
  if (!chat_open_) return;
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(10.0f, size.y - 60.0f), ImGuiCond_Always);
  ImGui::Begin("Chat", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  std::array<char, kChatMax + 1> buffer{};
  std::copy_n(chat_.begin(), std::min(chat_.size(), kChatMax), buffer.begin());
  if (focus_chat_) {
    ImGui::SetKeyboardFocusHere();
    focus_chat_ = false;
  }
  ImGui::SetNextItemWidth(360.0f);
  const bool entered = ImGui::InputText("##chat", buffer.data(), buffer.size(),
                                        ImGuiInputTextFlags_EnterReturnsTrue);
  chat_ = buffer.data();
  remember("chat");
  if (entered) {
    if (auto c = submit_chat()) out.push_back(*c);
  }
  ImGui::SameLine();
  if (ImGui::Button("Clear")) press(GuiButton::chat_clear, {});
  remember("Clear");
  ImGui::End();
}

void MasterGui::draw_info_bar(const MasterGuiState& s) {
  if (!s.info_bar) return;
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(size.x - 10.0f, 10.0f), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  ImGui::Begin("Info", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  std::vector<float> tx, rx, load, fps;
  for (const LoadSample& h : s.history) {
    tx.push_back(h.tx_kbps);
    rx.push_back(h.rx_kbps);
    load.push_back(h.load);
    fps.push_back(h.fps);
  }
  auto plot = [](const char* label, const std::vector<float>& v, bool red, float max) {
    if (red) ImGui::PushStyleColor(ImGuiCol_PlotLines, IM_COL32(230, 40, 40, 255));
    ImGui::PlotLines(label, v.empty() ? nullptr : v.data(), static_cast<int>(v.size()), 0, nullptr,
                     0.0f, max, ImVec2(120.0f, 32.0f));
    if (red) ImGui::PopStyleColor();
  };
  plot("Tx KB/s", tx, false, FLT_MAX);
  plot("Rx KB/s", rx, false, FLT_MAX);
  plot("Load", load, load_alarm(s), std::max(1.5f, s.load_threshold * 1.5f));
  plot("FPS", fps, fps_alarm(s), FLT_MAX);
  for (std::size_t i = 0; i < s.replicas.size(); ++i) {
    const glm::vec4 lc = light_color(s.replicas[i]);
    const ImVec4 c(lc.r, lc.g, lc.b, lc.a);
    const std::string id = "replica " + std::to_string(i);
    if (i > 0) ImGui::SameLine();
    ImGui::ColorButton(id.c_str(), c, ImGuiColorEditFlags_NoTooltip, ImVec2(16.0f, 16.0f));
    remember(id);
  }
  ImGui::End();
}

std::vector<GuiCommand> MasterGui::draw(const MasterGuiState& s, std::span<const HotKey> keys) {
  std::vector<GuiCommand> out;
  rects_.clear();
  for (HotKey k : keys) {
    if (auto c = hotkey(k, s)) out.push_back(*c);
  }
  draw_menu(s, out);
  draw_chat(out);
  draw_info_bar(s);
  return out;
}

}  // namespace imc::render
