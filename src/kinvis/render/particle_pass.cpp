#include "kinvis/render/particle_pass.hpp"

#include <algorithm>
#include <string>

namespace kinvis {

namespace {
// Shapes: 0 point, 1 perspective, 2 density, 3 disc, 4 stroke (ParticleShape).
const char* kVertex = R"(
// Vertex pulling: one non-instanced indexed draw, vertex 4 i + c is corner c of particle i
// (instanced draws of tiny quads are slow on llvmpipe).
struct Instance {
  vec4 posSize;    // world position, diameter (pixels or world)
  vec4 axisColor;  // disc: normal; stroke: tail position; w: the RGBA8 colour's bits
};
layout(std430, binding = 0) readonly buffer Instances { Instance u_instances[]; };
uniform mat4 u_viewFromWorld;
uniform mat4 u_clipFromView;
uniform vec2 u_viewport;
uniform float u_depthBias;
out vec2 v_uv;
out vec3 v_stroke;       // stroke: pixels along from the tail, across, length
flat out vec4 v_color;
flat out float v_radius;
void main() {
  Instance inst = u_instances[gl_VertexID >> 2];
  int c = gl_VertexID & 3;
  vec2 a_corner = vec2((c & 1) != 0 ? 1.0 : -1.0, (c & 2) != 0 ? 1.0 : -1.0);
  vec4 a_posSize = inst.posSize;
  vec3 a_axis = inst.axisColor.xyz;
  vec4 a_color = unpackUnorm4x8(floatBitsToUint(inst.axisColor.w));
  vec3 p = a_posSize.xyz;
  float size = a_posSize.w;
  v_color = a_color;
  v_uv = a_corner;
  v_radius = 0.5 * size;
  v_stroke = vec3(0.0);
  if (SHAPE == 3) {
    vec3 n = normalize(a_axis);
    vec3 t1 = normalize(abs(n.x) < 0.9 ? cross(n, vec3(1, 0, 0)) : cross(n, vec3(0, 1, 0)));
    vec3 t2 = cross(n, t1);
    vec3 w = p + u_depthBias * n + 0.5 * size * (a_corner.x * t1 + a_corner.y * t2);
    gl_Position = u_clipFromView * u_viewFromWorld * vec4(w, 1.0);
    return;
  }
  vec4 pv = u_viewFromWorld * vec4(p, 1.0);
  pv.xyz += u_depthBias * normalize(-pv.xyz);
  vec4 clip = u_clipFromView * pv;
  if (SHAPE == 1) {
    gl_Position = u_clipFromView * (pv + vec4(0.5 * size * a_corner, 0.0, 0.0));
    return;
  }
  if (SHAPE == 4) {
    // The straight chord from tail to head cuts under a curved surface by up to about half its
    // length: lift both ends toward the eye by that much more.
    float lift = 0.5 * length(a_axis - p);
    pv.xyz += lift * normalize(-pv.xyz);
    clip = u_clipFromView * pv;
    vec4 tv = u_viewFromWorld * vec4(a_axis, 1.0);
    tv.xyz += (u_depthBias + lift) * normalize(-tv.xyz);
    vec4 tclip = u_clipFromView * tv;
    if (clip.w <= 0.0 || tclip.w <= 0.0) { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); return; }
    vec2 half_vp = 0.5 * u_viewport;
    vec2 head = clip.xy / clip.w * half_vp, tail = tclip.xy / tclip.w * half_vp;
    vec2 d = head - tail;
    float len = length(d);
    vec2 dir = len > 1e-3 ? d / len : vec2(1.0, 0.0);
    vec2 perp = vec2(-dir.y, dir.x);
    float r = 0.5 * size;
    float along = a_corner.x > 0.0 ? len + r : -r;
    vec2 s = tail + dir * along + perp * (a_corner.y * r);
    float z = a_corner.x > 0.0 ? clip.z / clip.w : tclip.z / tclip.w;
    v_stroke = vec3(along, a_corner.y * r, len);
    gl_Position = vec4(s / half_vp, z, 1.0);
    return;
  }
  // Point and density: diameter in pixels, constant on screen. Billboards keep the depth of
  // their centre (only x, y are offset), so a tilted surface does not cut them in half.
  clip.xy += a_corner * size / u_viewport * clip.w;
  gl_Position = clip;
}
)";

const char* kFragment = R"(
in vec2 v_uv;
in vec3 v_stroke;
flat in vec4 v_color;
flat in float v_radius;
out vec4 o_color;
void main() {
  if (SHAPE == 4) {
    float along = v_stroke.x, len = v_stroke.z;
    float dx = along < 0.0 ? along : max(along - len, 0.0);
    if (dx * dx + v_stroke.y * v_stroke.y > v_radius * v_radius) discard;
    // Fade toward the tail: the older the position, the fainter (a temporal antialias).
    float age = len > 0.0 ? clamp(along / len, 0.0, 1.0) : 1.0;
    o_color = vec4(v_color.rgb, mix(0.12, 1.0, age));
    return;
  }
  float r2 = dot(v_uv, v_uv);
  if (r2 > 1.0) discard;
  // A darker rim keeps particles readable over surfaces of any brightness.
  o_color = vec4(v_color.rgb * (r2 > 0.6 ? 0.6 : 1.0), 1.0);
}
)";
}  // namespace

ParticlePass::ParticlePass() {
  // One program per shape: the shape is a compile-time constant, so each shader is branch-free.
  for (int shape = 0; shape < kShapeCount; ++shape) {
    const std::string header = "#version 450 core\n#define SHAPE " + std::to_string(shape) + "\n";
    programs_[shape] = std::make_unique<GlProgram>("particle pass (" + particleShapeName(ParticleShape(shape)) + ")",
                                                   (header + kVertex).c_str(),
                                                   (header + kFragment).c_str());
  }
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &instances_);
  glCreateBuffers(1, &indices_);
}

ParticlePass::~ParticlePass() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &instances_);
  glDeleteBuffers(1, &indices_);
}

void ParticlePass::draw(const CameraView& view, ParticleShape shape,
                        const std::vector<ParticleInstance>& instances, float depthBias) {
  if (instances.empty()) return;
  const size_t bytes = instances.size() * sizeof(ParticleInstance);
  if (bytes > capacity_) {
    capacity_ = bytes + bytes / 2;
    glNamedBufferData(instances_, GLsizeiptr(capacity_), nullptr, GL_STREAM_DRAW);
  }
  glNamedBufferSubData(instances_, 0, GLsizeiptr(bytes), instances.data());
  if (instances.size() > indexedParticles_) {
    // Two triangles per particle: corners (0, 1, 2) and (2, 1, 3). Grows, never shrinks.
    indexedParticles_ = instances.size() + instances.size() / 2;
    std::vector<uint32_t> index(6 * indexedParticles_);
    for (size_t i = 0; i < indexedParticles_; ++i) {
      const uint32_t b = uint32_t(4 * i);
      const uint32_t quad[6] = {b, b + 1, b + 2, b + 2, b + 1, b + 3};
      std::copy(quad, quad + 6, &index[6 * i]);
    }
    glNamedBufferData(indices_, GLsizeiptr(index.size() * sizeof(uint32_t)), index.data(),
                      GL_STATIC_DRAW);
    glVertexArrayElementBuffer(vao_, indices_);
  }

  const bool stroke = shape == ParticleShape::Stroke;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(stroke ? GL_FALSE : GL_TRUE);
  if (stroke) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  } else {
    glDisable(GL_BLEND);
  }
  glDisable(GL_CULL_FACE);
  const GlProgram& program = *programs_[int(shape)];
  program.use();
  program.set("u_viewFromWorld", view.viewFromWorld);
  program.set("u_clipFromView", view.clipFromView);
  program.set("u_viewport", Vec2f(float(view.width), float(view.height)));
  program.set("u_depthBias", depthBias);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, instances_);
  glBindVertexArray(vao_);
  glDrawElements(GL_TRIANGLES, GLsizei(6 * instances.size()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

}  // namespace kinvis
