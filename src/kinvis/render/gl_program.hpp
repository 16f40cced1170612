#pragma once
// Small OpenGL helpers: a linked shader program with uniform setters. Needs a current context.
#include <epoxy/gl.h>

#include <initializer_list>
#include <string>
#include <utility>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// "#version 450 core" and a #define per (name, value): the header of one variant of a shader
/// whose options are compile-time constants (llvmpipe runs both sides of a branch on a uniform).
std::string glslHeader(std::initializer_list<std::pair<const char*, std::string>> defines);

/// A linked vertex + fragment program; compile or link errors throw std::runtime_error with the log.
class GlProgram {
 public:
  /// Compiles and links; `name` labels error messages.
  GlProgram(const std::string& name, const char* vertexSource, const char* fragmentSource);
  /// A compute program.
  GlProgram(const std::string& name, const char* computeSource);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  /// glUseProgram.
  void use() const { glUseProgram(id_); }
  /// The GL name.
  GLuint id() const { return id_; }
  /// Sets a uniform of the program in use (unknown names are ignored, as GL does).
  void set(const char* name, const Mat4f& m) const;
  void set(const char* name, const Vec3f& v) const;
  void set(const char* name, const Vec2f& v) const;
  void set(const char* name, float v) const;
  void set(const char* name, int v) const;

 private:
  GLuint id_ = 0;
};

}  // namespace kinvis
