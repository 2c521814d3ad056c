// A linked GLSL program with cached uniform locations. Owns the GL program object;
// needs its GL context current. Not on the replicated path.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>

#include "base/error.h"

#include <glm/glm.hpp>

namespace imc::render {

class GlProgram {
 public:
  // Attribute locations are bound by the sources (layout(location = N)). Errors carry
  // the compiler's log: "program 'NAME': vertex shader: 0:12(3): error: ...".
  static base::Result<std::unique_ptr<GlProgram>> build(const std::string& name,
                                                        const char* vertex_src,
                                                        const char* fragment_src);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  void use();
  // Setters ignore uniforms the compiler optimised away.
  void set(const char* uniform, float v);
  void set(const char* uniform, int v);
  void set(const char* uniform, glm::vec2 v);
  void set(const char* uniform, glm::vec3 v);
  void set(const char* uniform, glm::vec4 v);
  void set(const char* uniform, const glm::mat4& m);
  void set(const char* uniform, const glm::mat3& m);

 private:
  GlProgram() = default;
  int location(const char* uniform);
  unsigned id_ = 0;
  std::unordered_map<std::string, int> locations_;
};

}  // namespace imc::render
