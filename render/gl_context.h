// A GLFW window with an OpenGL 3.3 core context (functions through libepoxy): hidden
// for offscreen work (tests, thumbnails, headless screenshots) or shown, undecorated
// and placed for the DAVE views. Owns the window; use it from the thread that made it.
// Not on the replicated path.
#pragma once

#include <memory>
#include <string>

#include "base/error.h"

struct GLFWwindow;

namespace imc::render {

struct WindowOptions {
  int width = 64;
  int height = 64;
  bool visible = false;
  bool decorated = true;
  int x = -1;  // placement when >= 0
  int y = -1;
  std::string title = "IMC";
};

class GlContext {
 public:
  // Errors: "GLFW: cannot initialise (...); is DISPLAY set?", "OpenGL: version 31 below 3.3".
  static base::Result<std::unique_ptr<GlContext>> create(const WindowOptions& options);

  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void make_current();
  GLFWwindow* window() const { return window_; }
  // For shown windows: draw into the window itself (framebuffer 0, full viewport),
  // present, and the window system's events.
  void bind_window_framebuffer();
  void swap_buffers();
  void poll_events();
  bool should_close() const;
  // "4.5 (Core Profile) Mesa 22.3.6", "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& version() const { return version_; }
  const std::string& renderer() const { return renderer_; }

 private:
  explicit GlContext(GLFWwindow* w) : window_(w) {}
  GLFWwindow* window_ = nullptr;
  std::string version_;
  std::string renderer_;
};

}  // namespace imc::render
