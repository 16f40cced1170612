#include "kinvis/render/surface_pass.hpp"

#include <vector>

namespace kinvis {

namespace {
const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_viewFromWorld;
uniform mat4 u_clipFromView;
out vec3 v_normal;
out vec3 v_position;
void main() {
  vec4 p = u_viewFromWorld * vec4(a_position, 1.0);
  v_position = p.xyz;
  v_normal = mat3(u_viewFromWorld) * a_normal;
  gl_Position = u_clipFromView * p;
}
)";

const char* kFragment = R"(#version 450 core
in vec3 v_normal;
in vec3 v_position;
uniform vec3 u_color;
uniform vec3 u_light;  // toward the light, view frame
uniform float u_ambient, u_diffuse, u_specular, u_shininess;
uniform int u_gooch;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  vec3 toEye = normalize(-v_position);
  if (dot(n, toEye) < 0.0) n = -n;  // two-sided
  float nl = dot(n, u_light);
  vec3 h = normalize(u_light + toEye);
  float spec = u_specular * pow(max(dot(n, h), 0.0), u_shininess);
  vec3 c;
  if (u_gooch != 0) {
    vec3 cool = vec3(0.0, 0.0, 0.40) + 0.25 * u_color;
    vec3 warm = vec3(0.40, 0.40, 0.0) + 0.55 * u_color;
    float k = 0.5 * (1.0 + nl);
    c = mix(cool, warm, k) + vec3(spec);
  } else {
    c = u_color * (u_ambient + u_diffuse * max(nl, 0.0)) + vec3(spec);
  }
  o_color = vec4(min(c, vec3(1.0)), 1.0);
}
)";
}  // namespace

SurfacePass::SurfacePass(const TriMesh& mesh) {
  program_ = std::make_unique<GlProgram>("surface pass", kVertex, kFragment);
  const size_t nv = mesh.positions.size();
  std::vector<Vec3f> normals(nv, Vec3f::Zero());
  for (const auto& t : mesh.triangles) {
    const Vec3f& a = mesh.positions[t[0]];
    const Vec3f n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);  // area-weighted
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  std::vector<float> interleaved(nv * 6);
  for (size_t i = 0; i < nv; ++i) {
    const Vec3f n = normals[i].norm() > 0 ? normals[i].normalized() : Vec3f(0, 0, 1);
    for (int k = 0; k < 3; ++k) {
      interleaved[6 * i + k] = mesh.positions[i][k];
      interleaved[6 * i + 3 + k] = n[k];
    }
  }
  indexCount_ = int(mesh.triangles.size() * 3);
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &vbo_);
  glCreateBuffers(1, &ibo_);
  glNamedBufferStorage(vbo_, GLsizeiptr(interleaved.size() * sizeof(float)),
                       interleaved.empty() ? nullptr : interleaved.data(), 0);
  glNamedBufferStorage(ibo_, GLsizeiptr(mesh.triangles.size() * sizeof(mesh.triangles[0])),
                       mesh.triangles.empty() ? nullptr : mesh.triangles.data(), 0);
  glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, 6 * sizeof(float));
  glVertexArrayElementBuffer(vao_, ibo_);
  for (GLuint a = 0; a < 2; ++a) {
    glEnableVertexArrayAttrib(vao_, a);
    glVertexArrayAttribFormat(vao_, a, 3, GL_FLOAT, GL_FALSE, a * 3 * sizeof(float));
    glVertexArrayAttribBinding(vao_, a, 0);
  }
}

SurfacePass::~SurfacePass() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &vbo_);
  glDeleteBuffers(1, &ibo_);
}

void SurfacePass::draw(const CameraView& view, const SurfaceStyle& style) const {
  if (indexCount_ == 0) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  program_->use();
  program_->set("u_viewFromWorld", view.viewFromWorld);
  program_->set("u_clipFromView", view.clipFromView);
  program_->set("u_color", style.color);
  program_->set("u_light", view.lightDirView);
  program_->set("u_ambient", style.ambient);
  program_->set("u_diffuse", style.diffuse);
  program_->set("u_specular", style.specular);
  program_->set("u_shininess", style.shininess);
  program_->set("u_gooch", style.gooch ? 1 : 0);
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace kinvis
