#include "kinvis/render/particle_pass.hpp"

namespace kinvis {

namespace {
// Shapes: 0 point, 1 perspective, 2 density, 3 disc, 4 stroke (ParticleShape).
const char* kVertex = R"(#version 450 core
layout(location = 0) in vec2 a_corner;    // unit quad corner in [-1,1]^2
layout(location = 1) in vec4 a_posSize;   // world position, diameter (pixels or world)
layout(location = 2) in vec3 a_axis;      // disc: normal; stroke: tail position
layout(location = 3) in vec4 a_color;
uniform mat4 u_viewFromWorld;
uniform mat4 u_clipFromView;
uniform vec2 u_viewport;
uniform int u_shape;
uniform float u_depthBias;
out vec2 v_uv;
out vec3 v_stroke;       // stroke: pixels along from the tail, across, length
flat out vec4 v_color;
flat out float v_radius;
flat out float v_depth;  // window depth of the particle centre
void main() {
  vec3 p = a_posSize.xyz;
  float size = a_posSize.w;
  v_color = a_color;
  v_uv = a_corner;
  v_radius = 0.5 * size;
  v_stroke = vec3(0.0);
  if (u_shape == 3) {
    vec3 n = normalize(a_axis);
    vec3 t1 = normalize(abs(n.x) < 0.9 ? cross(n, vec3(1, 0, 0)) : cross(n, vec3(0, 1, 0)));
    vec3 t2 = cross(n, t1);
    vec3 w = p + u_depthBias * n + 0.5 * size * (a_corner.x * t1 + a_corner.y * t2);
    gl_Position = u_clipFromView * u_viewFromWorld * vec4(w, 1.0);
    v_depth = 0.0;
    return;
  }
  vec4 pv = u_viewFromWorld * vec4(p, 1.0);
  pv.xyz += u_depthBias * normalize(-pv.xyz);
  vec4 clip = u_clipFromView * pv;
  v_depth = 0.5 + 0.5 * clip.z / clip.w;
  if (u_shape == 1) {
    gl_Position = u_clipFromView * (pv + vec4(0.5 * size * a_corner, 0.0, 0.0));
    return;
  }
  if (u_shape == 4) {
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
  // Point and density: diameter in pixels, constant on screen.
  clip.xy += a_corner * size / u_viewport * clip.w;
  gl_Position = clip;
}
)";

const char* kFragment = R"(#version 450 core
in vec2 v_uv;
in vec3 v_stroke;
flat in vec4 v_color;
flat in float v_radius;
flat in float v_depth;
uniform int u_shape;
out vec4 o_color;
void main() {
  if (u_shape == 4) {
    float along = v_stroke.x, len = v_stroke.z;
    float dx = along < 0.0 ? along : max(along - len, 0.0);
    if (dx * dx + v_stroke.y * v_stroke.y > v_radius * v_radius) discard;
    // Fade toward the tail: the older the position, the fainter (a temporal antialias).
    float age = len > 0.0 ? clamp(along / len, 0.0, 1.0) : 1.0;
    o_color = vec4(v_color.rgb, mix(0.12, 1.0, age));
    gl_FragDepth = gl_FragCoord.z;
    return;
  }
  float r2 = dot(v_uv, v_uv);
  if (r2 > 1.0) discard;
  // A darker rim keeps particles readable over surfaces of any brightness.
  o_color = vec4(v_color.rgb * (r2 > 0.6 ? 0.6 : 1.0), 1.0);
  gl_FragDepth = u_shape == 3 ? gl_FragCoord.z : v_depth;
}
)";
}  // namespace

ParticlePass::ParticlePass() {
  program_ = std::make_unique<GlProgram>("particle pass", kVertex, kFragment);
  const float corners[8] = {-1, -1, 1, -1, -1, 1, 1, 1};
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &quad_);
  glNamedBufferStorage(quad_, sizeof corners, corners, 0);
  glCreateBuffers(1, &instances_);
  glVertexArrayVertexBuffer(vao_, 0, quad_, 0, 2 * sizeof(float));
  glEnableVertexArrayAttrib(vao_, 0);
  glVertexArrayAttribFormat(vao_, 0, 2, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao_, 0, 0);
  glVertexArrayVertexBuffer(vao_, 1, instances_, 0, sizeof(ParticleInstance));
  glVertexArrayBindingDivisor(vao_, 1, 1);
  glEnableVertexArrayAttrib(vao_, 1);
  glVertexArrayAttribFormat(vao_, 1, 4, GL_FLOAT, GL_FALSE, offsetof(ParticleInstance, x));
  glEnableVertexArrayAttrib(vao_, 2);
  glVertexArrayAttribFormat(vao_, 2, 3, GL_FLOAT, GL_FALSE, offsetof(ParticleInstance, ax));
  glEnableVertexArrayAttrib(vao_, 3);
  glVertexArrayAttribFormat(vao_, 3, 4, GL_UNSIGNED_BYTE, GL_TRUE, offsetof(ParticleInstance, rgba));
  for (GLuint a = 1; a <= 3; ++a) glVertexArrayAttribBinding(vao_, a, 1);
}

ParticlePass::~ParticlePass() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &quad_);
  glDeleteBuffers(1, &instances_);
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
  program_->use();
  program_->set("u_viewFromWorld", view.viewFromWorld);
  program_->set("u_clipFromView", view.clipFromView);
  program_->set("u_viewport", Vec2f(float(view.width), float(view.height)));
  program_->set("u_shape", int(shape));
  program_->set("u_depthBias", depthBias);
  glBindVertexArray(vao_);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(instances.size()));
  glBindVertexArray(0);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

}  // namespace kinvis
