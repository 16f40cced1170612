#include "kinvis/render/surface_pass.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "kinvis/mesh/closed_surface.hpp"

namespace kinvis {

namespace {
const char* kSurfaceVertex = R"(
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

// PARTICLES, ORIENTED and GOOCH are compile-time constants (one program per combination):
// llvmpipe executes both sides of a branch on a uniform, texture fetches included.
const char* kSurfaceFragment = R"(
in vec3 v_normal;
in vec3 v_position;
in vec2 v_uv;
uniform vec3 u_color;
uniform sampler2DArray u_particleTex;
uniform float u_layerA, u_layerB, u_layerBlend;
uniform vec3 u_particleColor;
uniform sampler2D u_orientedTex;
uniform float u_orientedStrength;
uniform vec3 u_light;  // toward the light, view frame
uniform float u_ambient, u_diffuse, u_specular, u_shininess;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  vec3 toEye = normalize(-v_position);
  if (dot(n, toEye) < 0.0) n = -n;  // two-sided
  float nl = dot(n, u_light);
  vec3 h = normalize(u_light + toEye);
  float spec = u_specular * pow(max(dot(n, h), 0.0), u_shininess);
  vec3 base = u_color;
  if (ORIENTED) {  // Sec. VIII: strokes darken/lighten the material, lit as before
    float t = texture(u_orientedTex, v_uv).r;
    base *= mix(1.0, 0.35 + 1.3 * t, u_orientedStrength);
  }
  vec3 c;
  if (GOOCH) {
    vec3 cool = vec3(0.0, 0.0, 0.40) + 0.25 * base;
    vec3 warm = vec3(0.40, 0.40, 0.0) + 0.55 * base;
    float k = 0.5 * (1.0 + nl);
    c = mix(cool, warm, k) + vec3(spec);
  } else {
    c = base * (u_ambient + u_diffuse * max(nl, 0.0)) + vec3(spec);
  }
  if (PARTICLES) {  // Sec. V-A: two density levels blended, over the shaded surface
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
  for (const Vec3f& p : positions) box_.extend(p);
  // A closed surface is drawn with its faces wound outward, so that back faces can be culled.
  const ClosedSurface closed = findClosedSurface(positions, triangles);
  closed_ = closed.closed;
  const size_t inward = size_t(std::count(closed.reversed.begin(), closed.reversed.end(), 1));
  if (closed_) outward_ = inward == 0 ? 1 : inward == closed.reversed.size() ? -1 : 0;
  std::vector<std::array<int32_t, 3>> wound;
  if (inward > 0) {
    wound = triangles;
    for (size_t f = 0; f < wound.size(); ++f)
      if (closed.reversed[f]) std::swap(wound[f][1], wound[f][2]);
  }
  const auto& drawn = wound.empty() ? triangles : wound;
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
  glNamedBufferStorage(ibo_, GLsizeiptr(drawn.size() * sizeof(drawn[0])),
                       drawn.empty() ? nullptr : drawn.data(), 0);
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
  if (query_) glDeleteQueries(1, &query_);
}

bool SurfacePass::cullsBackFaces(const CameraView& view) const {
  if (!closed_) return false;
  // Back faces stay hidden unless the near or far plane cuts the surface open: every corner of
  // the box must lie strictly between them. Planes from the GL projection: z_clip / w_clip.
  const Mat4f& p = view.clipFromView;
  const float nearPlane = p(2, 3) / (p(2, 2) - 1.0f), farPlane = p(2, 3) / (p(2, 2) + 1.0f);
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3f c((corner & 1) ? box_.hi.x() : box_.lo.x(),
                  (corner & 2) ? box_.hi.y() : box_.lo.y(),
                  (corner & 4) ? box_.hi.z() : box_.lo.z());
    const float depth = -(view.viewFromWorld * c.homogeneous()).z();
    if (!(depth > nearPlane && depth < farPlane)) return false;
  }
  return true;
}

const GlProgram& SurfacePass::program(bool particles, bool oriented, bool gooch) const {
  const int key = (particles ? 1 : 0) | (oriented ? 2 : 0) | (gooch ? 4 : 0);
  auto& program = programs_[key];
  if (!program) {
    const std::string header = glslHeader({{"PARTICLES", particles ? "true" : "false"},
                                           {"ORIENTED", oriented ? "true" : "false"},
                                           {"GOOCH", gooch ? "true" : "false"}});
    program = std::make_unique<GlProgram>("surface pass", (header + kSurfaceVertex).c_str(),
                                          (header + kSurfaceFragment).c_str());
  }
  return *program;
}

void SurfacePass::draw(const CameraView& view, const SurfaceStyle& style,
                       const SurfaceParticleTexture* particles,
                       const SurfaceOrientedTexture* texture) const {
  if (indexCount_ == 0) return;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  if (cullsBackFaces(view)) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
  } else {
    glDisable(GL_CULL_FACE);
  }
  const bool baked = particles && particles->array;
  const bool oriented = texture && texture->texture;
  const GlProgram& program = this->program(baked, oriented, style.gooch);
  program.use();
  program.set("u_viewFromWorld", view.viewFromWorld);
  program.set("u_clipFromView", view.clipFromView);
  program.set("u_color", style.color);
  program.set("u_light", view.lightDirView);
  program.set("u_ambient", style.ambient);
  program.set("u_diffuse", style.diffuse);
  program.set("u_specular", style.specular);
  program.set("u_shininess", style.shininess);
  // Both samplers always name their own unit: a 2D and an array sampler on one unit fail the draw.
  program.set("u_particleTex", 0);
  program.set("u_orientedTex", 1);
  if (baked) {
    glBindTextureUnit(0, particles->array);
    program.set("u_layerA", float(particles->layerA));
    program.set("u_layerB", float(particles->layerB));
    program.set("u_layerBlend", particles->blend);
    program.set("u_particleColor", particles->color);
  }
  if (oriented) {
    glBindTextureUnit(1, texture->texture);
    program.set("u_orientedStrength", texture->strength);
  }
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr);
  lastFragments_ = 0;
  if (countWork_) {
    // The same triangles in the same cull state once more, writing nothing and with no depth
    // test: the query counts every fragment the rasteriser made of them.
    if (!query_) glCreateQueries(GL_SAMPLES_PASSED, 1, &query_);
    GLboolean colorMask[4];
    glGetBooleanv(GL_COLOR_WRITEMASK, colorMask);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_FALSE);
    glDisable(GL_DEPTH_TEST);
    glBeginQuery(GL_SAMPLES_PASSED, query_);
    glDrawElements(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr);
    glEndQuery(GL_SAMPLES_PASSED);
    GLuint64 fragments = 0;
    glGetQueryObjectui64v(query_, GL_QUERY_RESULT, &fragments);
    lastFragments_ = fragments;
    glColorMask(colorMask[0], colorMask[1], colorMask[2], colorMask[3]);
    glDepthMask(GL_TRUE);
    glEnable(GL_DEPTH_TEST);
  }
  glBindVertexArray(0);
  glDisable(GL_CULL_FACE);
}

}  // namespace kinvis
