#include "kinvis/render/gl_program.hpp"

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

GlProgram::GlProgram(const std::string& name, const char* vertexSource,
                     const char* fragmentSource) {
  GLuint vs = compile(name, GL_VERTEX_SHADER, vertexSource);
  GLuint fs = compile(name, GL_FRAGMENT_SHADER, fragmentSource);
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(id_, sizeof log, nullptr, log);
    glDeleteProgram(id_);
    throw std::runtime_error(name + ": program link failed: " + log);
  }
}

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
