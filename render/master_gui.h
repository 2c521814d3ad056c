// The master's Dear ImGui overlay (thesis §3.4.2): the main menu with its sub-menus,
// the chat line to the info screen, the info bar (traffic, load and frame-rate graphs,
// one light per replica) and the hotkeys. It draws from a plain state struct and
// returns what the user asked for as GuiCommands; the master turns them into its own
// commands. The buttons call press(), which tests call directly too.
// Owns only its navigation and chat text; call from the ImGui thread between
// ImGui::NewFrame and ImGui::Render. Not on the replicated path.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace imc::render {

enum class GuiAction : std::uint8_t {
  select_pipes,      // Modeller > Pipes
  select_landscape,  // Modeller > Landscape
  select_blob,       // Modeller > Blob
  reset_mesh,
  save_mesh,
  set_volume,      // value = 0..1
  set_muted,       // value = 0/1
  set_info_bar,    // value = 0/1
  set_debug_mesh,  // value = 0/1
  quit,
  send_chat,     // text = the message
  screenshot,    // of the scene, without the GUI
  undo,          // Undo (Ctrl+Z): the undo tool
  redo,          // Redo (Ctrl+Y): the redo tool
  set_colour,    // colour = the RGB to paint with (Colour page: a swatch or the picker)
  load_mesh,     // Library > a mesh: value = its load slot (0 = the newest)
  save_reduced,  // Library > Save at N %: value = the fraction of faces kept, (0, 1)
};

// Chat lines go to the info screen in this colour, apart from the modeller's messages.
inline constexpr glm::vec3 kChatColor{0.55f, 0.85f, 1.0f};

struct GuiCommand {
  GuiCommand() = default;
  GuiCommand(GuiAction a, float v = 0.0f, std::string t = {})
      : action(a), value(v), text(std::move(t)) {}  // NOLINT
  GuiAction action = GuiAction::quit;
  float value = 0.0f;
  std::string text;
  std::array<float, 4> colour{};  // set_colour: linear RGBA, alpha 1
  bool operator==(const GuiCommand&) const = default;
};

enum class ReplicaLight : std::uint8_t { inactive, online, failed };  // grey, green, red

struct LoadSample {
  float tx_kbps = 0.0f;
  float rx_kbps = 0.0f;
  float load = 0.0f;  // draw + calculate time as a share of the frame budget
  float fps = 0.0f;
};

struct MasterGuiState {
  float volume = 0.8f;
  bool muted = false;
  bool info_bar = true;
  bool debug_mesh = false;
  std::vector<ReplicaLight> replicas;
  std::vector<LoadSample> history;  // oldest first
  float load_threshold = 1.0f;      // the load graph turns red above this
  float fps_threshold = 30.0f;      // the frame-rate graph turns red below this
  // The mesh library's load slots, newest first (file names; the Library page).
  std::vector<std::string> library;
};

// The info bar's warnings: the load graph past its threshold, the frame rate below it.
bool load_alarm(const MasterGuiState& state);
bool fps_alarm(const MasterGuiState& state);
// Grey inactive, green online, red offline or diverged (RGBA 0..1).
glm::vec4 light_color(ReplicaLight light);

enum class MenuPage : std::uint8_t { main, modeller, settings, colour, library };

// What the buttons are.
enum class GuiButton : std::uint8_t {
  modeller,
  settings,
  back,
  pipes,
  landscape,
  blob,
  reset_mesh,
  save_mesh,
  quit,
  mute,
  info_bar,
  debug_mesh,
  chat_clear,
  undo,
  redo,
  colour,        // main page: the Colour page
  use_picked,    // Colour page: send the picker's colour
  library,       // the Library page: the mesh library's load slots
  save_reduced,  // Library page: save the active object at reduced quality
};

// Keys the master's window maps to (the window owns the real key codes).
enum class HotKey : std::uint8_t {
  quit,
  screenshot,
  toggle_sound,
  toggle_debug_mesh,
  open_chat,
  escape,
  undo,  // Ctrl+Z
  redo,  // Ctrl+Y
};

class MasterGui {
 public:
  // Draws the windows; returns the commands of this frame (buttons, slider, chat,
  // hotkeys) in the order they happened.
  std::vector<GuiCommand> draw(const MasterGuiState& state, std::span<const HotKey> keys = {});

  // What a button does: page changes stay inside, commands come out.
  std::optional<GuiCommand> press(GuiButton button, const MasterGuiState& state);
  std::optional<GuiCommand> hotkey(HotKey key, const MasterGuiState& state);
  // Enter in the chat line: the text goes out (nothing for an empty line), the line
  // clears and closes.
  std::optional<GuiCommand> submit_chat();

  MenuPage page() const { return page_; }
  bool chat_open() const { return chat_open_; }
  // The Colour page's picker (linear RGB); "Use colour" sends it as set_colour.
  const std::array<float, 3>& picked() const { return picked_; }
  void set_picked(std::array<float, 3> rgb) { picked_ = rgb; }
  // A palette swatch (room/palette.h index) as the Colour page's buttons send it.
  static GuiCommand palette_command(std::size_t index);
  const std::string& chat_text() const { return chat_; }
  // The Library page's reduced quality: the percentage of faces "Save at N %" keeps.
  int reduced_percent() const { return reduced_percent_; }
  void set_reduced_percent(int percent) { reduced_percent_ = std::clamp(percent, 5, 95); }
  void set_chat_text(std::string text) { chat_ = std::move(text); }
  // Screen rectangle (min, max) of a button label drawn in the last frame, for tests.
  std::optional<std::pair<glm::vec2, glm::vec2>> item_rect(const std::string& label) const;

 private:
  bool button(const char* label, GuiButton b, const MasterGuiState& s,
              std::vector<GuiCommand>& out);
  void draw_menu(const MasterGuiState& s, std::vector<GuiCommand>& out);
  void draw_chat(std::vector<GuiCommand>& out);
  void draw_colour_page(const MasterGuiState& s, std::vector<GuiCommand>& out);
  void draw_info_bar(const MasterGuiState& s);
  void remember(const std::string& label);

  MenuPage page_ = MenuPage::main;
  bool chat_open_ = false;
  int reduced_percent_ = 25;
  std::array<float, 3> picked_{1.0f, 1.0f, 1.0f};
  bool focus_chat_ = false;
  std::string chat_;
  std::map<std::string, std::pair<glm::vec2, glm::vec2>> rects_;
};

}  // namespace imc::render
