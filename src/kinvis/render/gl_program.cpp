#include "kinvis/render/gl_program.hpp"

#include <initializer_list>
#include <stdexcept>

namespace kinvis {

namespace {
GLuint compile(const std::string& name, GLenum type, const char* source) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(name + ": shader compile failed: " + log);
  }
  return shader;
}
}  // namespace

namespace {
// Links the compiled shaders into a program (deleting them); throws with the log on failure.
GLuint link(const std::string& name, std::initializer_list<GLuint> shaders) {
  const GLuint id = glCreateProgram();
  for (GLuint shader : shaders) glAttachShader(id, shader);
  glLinkProgram(id);
  for (GLuint shader : shaders) glDeleteShader(shader);
  GLint ok = 0;
  glGetProgramiv(id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(id, sizeof log, nullptr, log);
    glDeleteProgram(id);
    throw std::runtime_error(name + ": program link failed: " + log);
  }
  return id;
}
}  // namespace

std::string glslHeader(std::initializer_list<std::pair<const char*, std::string>> defines) {
  std::string header = "#version 450 core\n";
  for (const auto& [name, value] : defines) header += std::string("#define ") + name + " " + value + "\n";
  return header;
}

GlProgram::GlProgram(const std::string& name, const char* vertexSource,
                     const char* fragmentSource) {
  const GLuint vs = compile(name, GL_VERTEX_SHADER, vertexSource);
  GLuint fs = 0;
  try {
    fs = compile(name, GL_FRAGMENT_SHADER, fragmentSource);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = link(name, {vs, fs});
}

GlProgram::GlProgram(const std::string& name, const char* computeSource)
    : id_(link(name, {compile(name, GL_COMPUTE_SHADER, computeSource)})) {}

GlProgram::~GlProgram() {
  if (id_) glDeleteProgram(id_);
}

void GlProgram::set(const char* name, const Mat4f& m) const {
  glUniformMatrix4fv(glGetUniformLocation(id_, name), 1, GL_FALSE, m.data());
}
void GlProgram::set(const char* name, const Vec3f& v) const {
  glUniform3f(glGetUniformLocation(id_, name), v.x(), v.y(), v.z());
}
void GlProgram::set(const char* name, const Vec2f& v) const {
  glUniform2f(glGetUniformLocation(id_, name), v.x(), v.y());
}
void GlProgram::set(const char* name, float v) const {
  glUniform1f(glGetUniformLocation(id_, name), v);
}
void GlProgram::set(const char* name, int v) const {
  glUniform1i(glGetUniformLocation(id_, name), v);
}

}  // namespace kinvis
