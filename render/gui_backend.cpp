#include "render/gui_backend.h"

// epoxy/gl.h before anything that may include GL/gl.h (GLFW does).
#include <epoxy/gl.h>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

namespace imc::render {

base::Result<std::unique_ptr<GuiBackend>> GuiBackend::create(GLFWwindow* window,
                                                             bool install_callbacks) {
  auto failed = [](const char* what) {
    return base::Error{base::ErrorKind::unsupported, "ImGui", {}, what};
  };
  if (window == nullptr)
    return base::Error{base::ErrorKind::invalid_argument, "ImGui", {}, "no window"};
  std::unique_ptr<GuiBackend> b(new GuiBackend());
  b->context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(b->context_);
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini written next to the program
  ImGui::StyleColorsDark();
  if (!ImGui_ImplGlfw_InitForOpenGL(window, install_callbacks)) {
    ImGui::DestroyContext(b->context_);
    b->context_ = nullptr;
    return failed("GLFW backend failed");
  }
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext(b->context_);
    b->context_ = nullptr;
    return failed("OpenGL 3 backend failed");
  }
  return b;
}

GuiBackend::~GuiBackend() {
  if (context_ == nullptr) return;
  ImGui::SetCurrentContext(context_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(context_);
}

void GuiBackend::begin_frame() {
  ImGui::SetCurrentContext(context_);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void GuiBackend::end_frame() {
  ImGui::SetCurrentContext(context_);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace imc::render
