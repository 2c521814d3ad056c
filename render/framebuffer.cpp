#include "render/framebuffer.h"

#include <algorithm>
#include <cstdio>

#include <epoxy/gl.h>

namespace imc::render {

base::Result<std::unique_ptr<Framebuffer>> Framebuffer::create(int width, int height) {
  const std::string where = "framebuffer " + std::to_string(width) + "x" + std::to_string(height);
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size) {
    return base::Error{base::ErrorKind::invalid_argument,
                       where,
                       {},
                       "size outside 1.." + std::to_string(max_size)};
  }
  std::unique_ptr<Framebuffer> fb(new Framebuffer());
  fb->width_ = width;
  fb->height_ = height;
  glGenFramebuffers(1, &fb->fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fb->fbo_);
  glGenRenderbuffers(1, &fb->colour_);
  glBindRenderbuffer(GL_RENDERBUFFER, fb->colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fb->colour_);
  glGenRenderbuffers(1, &fb->depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, fb->depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                            fb->depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "0x%04x", status);
    return base::Error{base::ErrorKind::unsupported, where, {}, std::string("status ") + hex};
  }
  return fb;
}

Framebuffer::~Framebuffer() {
  glDeleteRenderbuffers(1, &depth_);
  glDeleteRenderbuffers(1, &colour_);
  glDeleteFramebuffers(1, &fbo_);
}

void Framebuffer::bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

Image Framebuffer::read_pixels() {
  Image img(width_, height_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, img.rgba.data());
  // GL's first row is the bottom one; images are stored top row first.
  const std::size_t row = static_cast<std::size_t>(width_) * 4;
  for (int y = 0; y < height_ / 2; ++y) {
    std::swap_ranges(img.rgba.begin() + static_cast<std::ptrdiff_t>(y * row),
                     img.rgba.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                     img.rgba.begin() + static_cast<std::ptrdiff_t>((height_ - 1 - y) * row));
  }
  return img;
}

}  // namespace imc::render
