#include "kinvis/render/surface_pass.hpp"

#include <vector>

namespace kinvis {

namespace {
const char* kVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_viewFromWorld;
uniform mat4 u_clipFromView;
out vec3 v_normal;
out vec3 v_position;
out vec2 v_uv;
void main() {
  vec4 p = u_viewFromWorld * vec4(a_position, 1.0);
  v_position = p.xyz;
  v_uv = a_uv;
  v_normal = mat3(u_viewFromWorld) * a_normal;
  gl_Position = u_clipFromView * p;
}
)";

const char* kFragment = R"(#version 450 core
in vec3 v_normal;
in vec3 v_position;
in vec2 v_uv;
uniform vec3 u_color;
uniform int u_particles;             // 1: a baked particle texture lies on the surface
uniform sampler2DArray u_particleTex;
uniform float u_layerA, u_layerB, u_layerBlend;
uniform vec3 u_particleColor;
uniform int u_oriented;              // 1: a static oriented texture modulates the colour
uniform sampler2D u_orientedTex;
uniform float u_orientedStrength;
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
  vec3 base = u_color;
  if (u_oriented != 0) {  // Sec. VIII: strokes darken/lighten the material, lit as before
    float t = texture(u_orientedTex, v_uv).r;
    base *= mix(1.0, 0.35 + 1.3 * t, u_orientedStrength);
  }
  vec3 c;
  if (u_gooch != 0) {
    vec3 cool = vec3(0.0, 0.0, 0.40) + 0.25 * base;
    vec3 warm = vec3(0.40, 0.40, 0.0) + 0.55 * base;
    float k = 0.5 * (1.0 + nl);
    c = mix(cool, warm, k) + vec3(spec);
  } else {
    c = base * (u_ambient + u_diffuse * max(nl, 0.0)) + vec3(spec);
  }
  if (u_particles != 0) {  // Sec. V-A: two density levels blended, over the shaded surface
    float a = texture(u_particleTex, vec3(v_uv, u_layerA)).r;
    float b = texture(u_particleTex, vec3(v_uv, u_layerB)).r;
    float coverage = mix(a, b, u_layerBlend);
    vec3 lit = u_particleColor * (0.45 + 0.55 * max(nl, 0.0)) + vec3(0.6 * spec);
    c = mix(c, lit, coverage);
  }
  o_color = vec4(min(c, vec3(1.0)), 1.0);
}
)";
}  // namespace

namespace {

// Area-weighted vertex normals.
std::vector<Vec3f> vertexNormals(const TriMesh& mesh) {
  std::vector<Vec3f> normals(mesh.positions.size(), Vec3f::Zero());
  for (const auto& t : mesh.triangles) {
    const Vec3f& a = mesh.positions[t[0]];
    const Vec3f n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  for (Vec3f& n : normals) n = n.norm() > 0 ? Vec3f(n.normalized()) : Vec3f(0, 0, 1);
  return normals;
}

}  // namespace

SurfacePass::SurfacePass(const TriMesh& mesh) {
  upload(mesh.positions, vertexNormals(mesh), {}, mesh.triangles);
}

SurfacePass::SurfacePass(const AtlasMesh& mesh) {
  upload(mesh.positions, mesh.normals, mesh.uv, mesh.triangles);
}

void SurfacePass::upload(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
                         const std::vector<Vec2f>& uv,
                         const std::vector<std::array<int32_t, 3>>& triangles) {
  program_ = std::make_unique<GlProgram>("surface pass", kVertex, kFragment);
  const size_t nv = positions.size();
  std::vector<float> interleaved(nv * 8, 0.0f);  // position, normal, uv
  for (size_t i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) {
      interleaved[8 * i + k] = positions[i][k];
      interleaved[8 * i + 3 + k] = normals[i][k];
    }
    if (!uv.empty()) interleaved[8 * i + 6] = uv[i].x(), interleaved[8 * i + 7] = uv[i].y();
  }
  indexCount_ = int(triangles.size() * 3);
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &vbo_);
  glCreateBuffers(1, &ibo_);
  glNamedBufferStorage(vbo_, GLsizeiptr(interleaved.size() * sizeof(float)),
                       interleaved.empty() ? nullptr : interleaved.data(), 0);
  glNamedBufferStorage(ibo_, GLsizeiptr(triangles.size() * sizeof(triangles[0])),
                       triangles.empty() ? nullptr : triangles.data(), 0);
  glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, 8 * sizeof(float));
  glVertexArrayElementBuffer(vao_, ibo_);
  for (GLuint a = 0; a < 3; ++a) {
    glEnableVertexArrayAttrib(vao_, a);
    glVertexArrayAttribFormat(vao_, a, a == 2 ? 2 : 3, GL_FLOAT, GL_FALSE, a * 3 * sizeof(float));
    glVertexArrayAttribBinding(vao_, a, 0);
  }
}

SurfacePass::~SurfacePass() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &vbo_);
  glDeleteBuffers(1, &ibo_);
}

void SurfacePass::draw(const CameraView& view, const SurfaceStyle& style,
                       const SurfaceParticleTexture* particles,
                       const SurfaceOrientedTexture* texture) const {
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
  // Both samplers always name their own unit: a 2D and an array sampler on one unit fail the draw.
  program_->set("u_particleTex", 0);
  program_->set("u_orientedTex", 1);
  program_->set("u_particles", particles && particles->array ? 1 : 0);
  if (particles && particles->array) {
    glBindTextureUnit(0, particles->array);
    program_->set("u_layerA", float(particles->layerA));
    program_->set("u_layerB", float(particles->layerB));
    program_->set("u_layerBlend", particles->blend);
    program_->set("u_particleColor", particles->color);
  }
  const bool oriented = texture && texture->texture;
  program_->set("u_oriented", oriented ? 1 : 0);
  if (oriented) {
    glBindTextureUnit(1, texture->texture);
    program_->set("u_orientedStrength", texture->strength);
  }
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

}  // namespace kinvis
