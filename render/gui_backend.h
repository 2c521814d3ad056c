// Dear ImGui on a GLFW window with the OpenGL 3 renderer (Debian's libimgui-dev
// backends): the master program draws MasterGui through it over its scene view. Owns
// the ImGui context; one per window, used from the window's thread. Not replicated.
#pragma once

#include <memory>

#include "base/error.h"

struct GLFWwindow;
struct ImGuiContext;

namespace imc::render {

class GuiBackend {
 public:
  // install_callbacks: let ImGui chain GLFW's input callbacks (off for hidden windows).
  // Errors: "ImGui: no window", "ImGui: GLFW backend failed", ...
  static base::Result<std::unique_ptr<GuiBackend>> create(GLFWwindow* window,
                                                          bool install_callbacks);
  ~GuiBackend();
  GuiBackend(const GuiBackend&) = delete;
  GuiBackend& operator=(const GuiBackend&) = delete;

  void begin_frame();  // ImGui::NewFrame with the window's size and input
  void end_frame();    // ImGui::Render and draw into the bound framebuffer

 private:
  GuiBackend() = default;
  ImGuiContext* context_ = nullptr;
};

}  // namespace imc::render
