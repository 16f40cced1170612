#pragma once
// Small OpenGL helpers: a linked shader program with uniform setters. Needs a current context.
#include <epoxy/gl.h>

#include <string>

#include "kinvis/core/types.hpp"

namespace kinvis {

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
