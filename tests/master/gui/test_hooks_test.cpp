// The end-to-end tests' scripted input of imc-master (master/gui/test_hooks.h): the
// --test-keys / --test-gui lists and the --test-joystick script, with the exact error
// for each malformed item, and what a --test-gui action presses.
#include "master/gui/test_hooks.h"

#define GLFW_INCLUDE_NONE  // the key codes only
#include <GLFW/glfw3.h>
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

namespace imc::master::gui {

namespace {

std::string script_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::path(IMC_BINARY_DIR) / "tests" / "test_hooks";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("test hooks: --test-gui parses FRAME:ACTION lists and names a bad item") {
  auto ok =
      parse_test_gui("2:chat=hello there,12:blob,30:pipes,31:landscape,32:save,33:reset,40:debug");
  REQUIRE(ok);
  CHECK(ok->size() == 7);
  CHECK(ok->front() == std::pair<std::uint64_t, std::string>{2, "chat=hello there"});
  CHECK(ok->back() == std::pair<std::uint64_t, std::string>{40, "debug"});
  const char* expected =
      "expected FRAME:ACTION with ACTION one of pipes landscape blob save save_reduced reset undo "
      "redo debug "
      "chat=TEXT";
  CHECK(parse_test_gui("3:blob,x:pipes").error().message() ==
        std::string("'x:pipes': ") + expected);
  CHECK(parse_test_gui("4:chat=").error().message() == std::string("'4:chat=': ") + expected);
  CHECK(parse_test_gui("5:quit").error().message() == std::string("'5:quit': ") + expected);
  CHECK(parse_test_gui("").value().empty());
  auto undo = parse_test_gui("6:undo,7:redo");
  REQUIRE(undo);
  CHECK(undo->back() == std::pair<std::uint64_t, std::string>{7, "redo"});
  render::MasterGui gui;
  const render::MasterGuiState state;
  CHECK(play_test_gui("undo", gui, state) == render::GuiCommand{render::GuiAction::undo});
  CHECK(play_test_gui("redo", gui, state) == render::GuiCommand{render::GuiAction::redo});
  auto ctrl = parse_test_keys("3:ctrl+z,4:ctrl+y");
  REQUIRE(ctrl);
  CHECK(*ctrl == std::vector<std::pair<std::uint64_t, int>>{{3, GLFW_KEY_Z | kCtrlKey},
                                                            {4, GLFW_KEY_Y | kCtrlKey}});
}

TEST_CASE("test hooks: --test-keys maps key names to GLFW codes and names a bad item") {
  auto keys = parse_test_keys("5:c,9:p,10:m,11:d,12:t,13:F10,14:Escape");
  REQUIRE(keys);
  CHECK(*keys == std::vector<std::pair<std::uint64_t, int>>{{5, GLFW_KEY_C},
                                                            {9, GLFW_KEY_P},
                                                            {10, GLFW_KEY_M},
                                                            {11, GLFW_KEY_D},
                                                            {12, GLFW_KEY_T},
                                                            {13, GLFW_KEY_F10},
                                                            {14, GLFW_KEY_ESCAPE}});
  const char* expected = "expected FRAME:KEY with KEY one of c p m d t F10 Escape ctrl+z ctrl+y";
  CHECK(parse_test_keys("5:c,7:q").error().message() == std::string("'7:q': ") + expected);
  CHECK(parse_test_keys("x:c").error().message() == std::string("'x:c': ") + expected);
  CHECK(parse_test_keys("12").error().message() == std::string("'12': ") + expected);
}

TEST_CASE("test hooks: a --test-joystick script holds each state for its frames") {
  const std::string path = script_file("ok.states",
                                       "# comment\n"
                                       "2  1 0 axes 0 -0.5\n"
                                       "\n"
                                       "1  0 1   # trailing comment\n");
  auto frames = read_joystick_script(path);
  REQUIRE(frames);
  REQUIRE(frames->size() == 3);
  CHECK(frames->at(0).present);
  CHECK(frames->at(0).name == "test joystick");
  CHECK(frames->at(1).buttons == std::vector<std::uint8_t>{1, 0});
  CHECK(frames->at(1).axes == std::vector<float>{0.0f, -0.5f});
  CHECK(frames->at(2).buttons == std::vector<std::uint8_t>{0, 1});
  CHECK(frames->at(2).axes.empty());
}

TEST_CASE("test hooks: a bad --test-joystick script names the file and the line") {
  auto error = [](const std::string& name, const std::string& text) {
    return read_joystick_script(script_file(name, text)).error().message();
  };
  const std::string dir = (std::filesystem::path(IMC_BINARY_DIR) / "tests" / "test_hooks").string();
  CHECK(error("words.states", "1 0\nfast 1\n") ==
        dir + "/words.states:2: expected FRAMES b0 b1 ... [axes a0 ...]");
  CHECK(error("frames.states", "0 1\n") == dir + "/frames.states:1: FRAMES must be 1..100000");
  CHECK(error("button.states", "3 0 2\n") ==
        dir + "/button.states:1: '2' is not a button state 0 or 1");
  CHECK(error("axis.states", "3 0 axes 1.5\n") ==
        dir + "/axis.states:1: '1.5' is not an axis value in -1..1");
  CHECK(error("empty.states", "# nothing\n") == dir + "/empty.states: no joystick states");
  CHECK(read_joystick_script("/nonexistent/x.states").error().message() ==
        "/nonexistent/x.states: cannot open");
}

TEST_CASE("test hooks: a --test-gui action presses the GUI's button or sends the chat line") {
  render::MasterGui gui;
  render::MasterGuiState state;
  auto blob = play_test_gui("blob", gui, state);
  REQUIRE(blob);
  CHECK(blob->action == render::GuiAction::select_blob);
  auto chat = play_test_gui("chat=hello DAVE", gui, state);
  REQUIRE(chat);
  CHECK(chat->action == render::GuiAction::send_chat);
  CHECK(chat->text == "hello DAVE");
}

}  // namespace imc::master::gui
