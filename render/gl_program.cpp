#include "render/gl_program.h"

#include <vector>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

namespace imc::render {

namespace {
// The shader compiled, or the compiler's log: "vertex shader: 0:12(3): error: ...".
base::Status compile(GLuint shader, const char* src, const char* stage) {
  glShaderSource(shader, 1, &src, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return base::Ok{};
  GLint len = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(static_cast<std::size_t>(len > 1 ? len : 1), '\0');
  glGetShaderInfoLog(shader, len, nullptr, log.data());
  return base::Error{base::ErrorKind::syntax, "", {}, std::string(stage) + ": " + log.data()};
}

// The program linked, or the linker's log: "link: ...".
base::Status link(GLuint program, GLuint vs, GLuint fs) {
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == GL_TRUE) return base::Ok{};
  GLint len = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(static_cast<std::size_t>(len > 1 ? len : 1), '\0');
  glGetProgramInfoLog(program, len, nullptr, log.data());
  return base::Error{base::ErrorKind::syntax, "", {}, std::string("link: ") + log.data()};
}
}  // namespace

base::Result<std::unique_ptr<GlProgram>> GlProgram::build(const std::string& name,
                                                          const char* vertex_src,
                                                          const char* fragment_src) {
  GLuint vs = glCreateShader(GL_VERTEX_SHADER);
  GLuint fs = glCreateShader(GL_FRAGMENT_SHADER);
  std::unique_ptr<GlProgram> p(new GlProgram());
  base::Status built = compile(vs, vertex_src, "vertex shader");
  if (built) built = compile(fs, fragment_src, "fragment shader");
  if (built) {
    p->id_ = glCreateProgram();
    built = link(p->id_, vs, fs);
  }
  glDeleteShader(vs);
  glDeleteShader(fs);
  if (!built) return std::move(built).error().within("program '" + name + "'");
  return p;
}

GlProgram::~GlProgram() {
  if (id_ != 0) glDeleteProgram(id_);
}

void GlProgram::use() {
  glUseProgram(id_);
}

int GlProgram::location(const char* uniform) {
  auto it = locations_.find(uniform);
  if (it != locations_.end()) return it->second;
  const int loc = glGetUniformLocation(id_, uniform);
  locations_.emplace(uniform, loc);
  return loc;
}

void GlProgram::set(const char* u, float v) {
  glUniform1f(location(u), v);
}
void GlProgram::set(const char* u, int v) {
  glUniform1i(location(u), v);
}
void GlProgram::set(const char* u, glm::vec2 v) {
  glUniform2fv(location(u), 1, glm::value_ptr(v));
}
void GlProgram::set(const char* u, glm::vec3 v) {
  glUniform3fv(location(u), 1, glm::value_ptr(v));
}
void GlProgram::set(const char* u, glm::vec4 v) {
  glUniform4fv(location(u), 1, glm::value_ptr(v));
}
void GlProgram::set(const char* u, const glm::mat4& m) {
  glUniformMatrix4fv(location(u), 1, GL_FALSE, glm::value_ptr(m));
}
void GlProgram::set(const char* u, const glm::mat3& m) {
  glUniformMatrix3fv(location(u), 1, GL_FALSE, glm::value_ptr(m));
}

}  // namespace imc::render
