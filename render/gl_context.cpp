#include "render/gl_context.h"

// epoxy/gl.h before anything that may include GL/gl.h (GLFW does).
#include <epoxy/gl.h>

// epoxy must come before GLFW so GLFW does not pull in the system GL header.
#include <GLFW/glfw3.h>

namespace imc::render {

namespace {
std::string g_last_glfw_error;  // only touched from the thread creating contexts

void on_glfw_error(int code, const char* text) {
  g_last_glfw_error = std::to_string(code) + " " + (text != nullptr ? text : "");
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}
}  // namespace

base::Result<std::unique_ptr<GlContext>> GlContext::create(const WindowOptions& options) {
  using base::ErrorKind;
  static const bool initialised = [] {
    glfwSetErrorCallback(on_glfw_error);
    return glfwInit() == GLFW_TRUE;
  }();
  if (!initialised) {
    return base::Error{ErrorKind::io,
                       "GLFW",
                       {},
                       "cannot initialise (" + g_last_glfw_error + "); is DISPLAY set?"};
  }
  if (options.width <= 0 || options.height <= 0) {
    return base::Error{ErrorKind::invalid_argument,
                       "GLFW",
                       {},
                       "window size " + std::to_string(options.width) + "x" +
                           std::to_string(options.height) + " is not positive"};
  }
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_DECORATED, options.decorated ? GLFW_TRUE : GLFW_FALSE);
  g_last_glfw_error.clear();
  GLFWwindow* w =
      glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (w == nullptr) {
    return base::Error{ErrorKind::io,
                       "GLFW",
                       {},
                       "cannot create a GL 3.3 core window (" + g_last_glfw_error + ")"};
  }
  if (options.x >= 0 && options.y >= 0) glfwSetWindowPos(w, options.x, options.y);
  std::unique_ptr<GlContext> ctx(new GlContext(w));
  ctx->make_current();
  if (epoxy_gl_version() < 33) {
    return base::Error{ErrorKind::unsupported,
                       "OpenGL",
                       {},
                       "version " + std::to_string(epoxy_gl_version()) + " below 3.3"};
  }
  ctx->version_ = gl_string(GL_VERSION);
  ctx->renderer_ = gl_string(GL_RENDERER);
  return ctx;
}

GlContext::~GlContext() {
  if (window_ != nullptr) glfwDestroyWindow(window_);
}

void GlContext::make_current() {
  glfwMakeContextCurrent(window_);
}

void GlContext::bind_window_framebuffer() {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
}

void GlContext::swap_buffers() {
  glfwSwapBuffers(window_);
}
void GlContext::poll_events() {
  glfwPollEvents();
}
bool GlContext::should_close() const {
  return glfwWindowShouldClose(window_) == GLFW_TRUE;
}

}  // namespace imc::render
