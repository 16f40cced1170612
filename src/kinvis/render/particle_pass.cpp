#include "kinvis/render/particle_pass.hpp"

#include <algorithm>
#include <string>

namespace kinvis {

namespace {
// Shapes: 0 point, 1 perspective, 2 density, 3 disc, 4 stroke (ParticleShape).
const char* kParticleVertex = R"(
// Vertex pulling: one non-instanced draw (instanced draws of tiny quads are slow on llvmpipe),
// vertex 3 i + c being corner c of particle i. Each particle is one triangle around its shape
// (round shapes: the equilateral triangle around the unit circle; strokes: the triangle around
// the capsule's rectangle): half the triangles of a quad, which is what the rasteriser's cost
// follows for small particles, for 30 % (round) or 100 % (stroke) more fragments. Few varyings
// for the same reason: the rasteriser stores and reads set-up data per triangle and varying.
struct Instance {
  vec4 posSize;    // world position, diameter (pixels or world)
  vec4 axisColor;  // disc: normal; stroke: tail position; w: the RGBA8 colour's bits
};
layout(std430, binding = 0) readonly buffer Instances { Instance u_instances[]; };
uniform mat4 u_viewFromWorld;
uniform mat4 u_clipFromView;
uniform vec2 u_viewport;
uniform float u_depthBias;
#if OCCLUSION
// The farthest depth drawn so far per tile (OcclusionTiles): a particle nearer than none of the
// tiles under its screen rectangle is hidden; its triangle collapses to a point, which the
// rasteriser drops at set-up (a triangle outside the clip volume would cost more).
layout(binding = 0) uniform sampler2D u_tiles;
bool hidden(vec2 lo, vec2 hi, float nearestDepth) {
  ivec2 last = textureSize(u_tiles, 0) - 1;
  ivec2 a = clamp(ivec2(floor((lo - 1.0) / TILE)), ivec2(0), last);
  ivec2 b = clamp(ivec2(floor((hi + 1.0) / TILE)), ivec2(0), last);
  if (any(greaterThan(b - a, ivec2(2)))) return false;  // large on screen: rare, and drawn
  float farthest = 0.0;
  for (int y = a.y; y <= b.y; ++y)
    for (int x = a.x; x <= b.x; ++x) farthest = max(farthest, texelFetch(u_tiles, ivec2(x, y), 0).r);
  return nearestDepth > farthest + 1e-6;
}
#else
bool hidden(vec2 lo, vec2 hi, float nearestDepth) { return false; }
#endif
float windowDepth(vec4 clip) { return 0.5 * clip.z / clip.w + 0.5; }
const vec4 kDropped = vec4(0.0, 0.0, 0.0, 1.0);  // all three corners here: a triangle of no area
#if SHAPE <= 2
flat out uvec4 v_circle;  // screen circle: centre (window pixels), radius (pixels), colour bits
#elif SHAPE == 3
out vec2 v_uv;            // position on the disc, radius 1
flat out uint v_color;
#else
out vec2 v_stroke;        // pixels along the stroke from the tail, across it
flat out uvec4 v_capsule; // colour bits, radius (pixels), length (pixels)
#endif
void main() {
  Instance inst = u_instances[gl_VertexID / 3];
  int c = gl_VertexID % 3;
  vec2 corner = c == 0 ? vec2(0.0, 2.0) : vec2(c == 1 ? -1.7320508 : 1.7320508, -1.0);
  vec3 p = inst.posSize.xyz;
  float size = inst.posSize.w;
  vec3 axis = inst.axisColor.xyz;
  uint color = floatBitsToUint(inst.axisColor.w);
  vec2 halfViewport = 0.5 * u_viewport;
#if SHAPE == 3
  // No normalize() of a vector that may be zero: llvmpipe also shades the padding lanes of a
  // vertex batch, whose inputs are zero, and a NaN position there sends the whole batch through
  // its clipping path (measured: twice the vertex cost). A disc without a normal faces the camera.
  vec4 pv = u_viewFromWorld * vec4(p, 1.0);
  vec3 toEye = transpose(mat3(u_viewFromWorld)) * -pv.xyz;
  vec3 n = dot(axis, axis) > 1e-20 ? axis : toEye;
  n *= inversesqrt(max(dot(n, n), 1e-30));
  vec3 t1 = abs(n.x) < 0.9 ? cross(n, vec3(1, 0, 0)) : cross(n, vec3(0, 1, 0));
  t1 *= inversesqrt(max(dot(t1, t1), 1e-30));
  vec3 t2 = cross(n, t1);
  vec3 w = p + u_depthBias * n + 0.5 * size * (corner.x * t1 + corner.y * t2);
  gl_Position = u_clipFromView * u_viewFromWorld * vec4(w, 1.0);
  v_uv = corner;
  v_color = color;
  // The disc's circle lies within its radius of the (lifted) centre, in depth too.
  vec4 centreView = pv + vec4(u_depthBias * mat3(u_viewFromWorld) * n, 0.0);
  vec4 centreClip = u_clipFromView * centreView;
  vec4 nearClip = u_clipFromView * (centreView + vec4(0.5 * size * normalize(-centreView.xyz), 0.0));
  float reach = 0.5 * size * u_clipFromView[1][1] * halfViewport.y / max(nearClip.w, 1e-6);
  vec2 centre = (centreClip.xy / centreClip.w + 1.0) * halfViewport;
  if (centreClip.w > 0.0 && nearClip.w > 0.0 &&
      hidden(centre - reach, centre + reach, windowDepth(nearClip)))
    gl_Position = kDropped;
#else
  vec4 pv = u_viewFromWorld * vec4(p, 1.0);
  pv.xyz += u_depthBias * normalize(-pv.xyz);
  vec4 clip = u_clipFromView * pv;
#if SHAPE == 4
  // The straight chord from tail to head cuts under a curved surface by up to about half its
  // length: lift both ends toward the eye by that much more.
  float lift = 0.5 * length(axis - p);
  pv.xyz += lift * normalize(-pv.xyz);
  clip = u_clipFromView * pv;
  vec4 tv = u_viewFromWorld * vec4(axis, 1.0);
  tv.xyz += (u_depthBias + lift) * normalize(-tv.xyz);
  vec4 tclip = u_clipFromView * tv;
  if (clip.w <= 0.0 || tclip.w <= 0.0) { gl_Position = vec4(2.0, 2.0, 2.0, 1.0); return; }
  vec2 head = clip.xy / clip.w * halfViewport, tail = tclip.xy / tclip.w * halfViewport;
  vec2 d = head - tail;
  float len = length(d);
  vec2 dir = len > 1e-3 ? d / len : vec2(1.0, 0.0);
  vec2 perp = vec2(-dir.y, dir.x);
  // The capsule lies in the rectangle along [-r, len + r], across [-r, r]; the triangle with
  // its base (across [-2r, 2r]) at the tail end and its apex at along = 2 len + 3r holds it.
  // Depth runs linearly from the tail's at along = -r to the head's at along = len + r.
  float r = 0.5 * size;
  float along = c == 0 ? 2.0 * len + 3.0 * r : -r;
  float across = c == 0 ? 0.0 : (c == 1 ? -2.0 : 2.0) * r;
  vec2 s = tail + dir * along + perp * across;
  float zt = tclip.z / tclip.w, zh = clip.z / clip.w;
  float z = c == 0 ? zt + 2.0 * (zh - zt) : zt;
  gl_Position = vec4(s / halfViewport, z, 1.0);
  vec2 screenHead = head + halfViewport, screenTail = tail + halfViewport;
  if (hidden(min(screenHead, screenTail) - r, max(screenHead, screenTail) + r,
             min(windowDepth(clip), windowDepth(tclip))))
    gl_Position = kDropped;
  v_stroke = vec2(along, across);
  v_capsule = uvec4(color, floatBitsToUint(r), floatBitsToUint(len), 0u);
#else
  // Billboards keep the depth of their centre (only x, y are offset), so a tilted surface does
  // not cut them in half. Point and density: diameter in pixels, constant on screen.
  // Perspective: diameter in world units in a plane facing the camera, which projects to an
  // exact circle.
  float radiusPixels = SHAPE == 1 ? 0.5 * size * u_clipFromView[1][1] * halfViewport.y / clip.w
                                  : 0.5 * size;
  vec2 centre = (clip.xy / clip.w + 1.0) * halfViewport;
  bool gone = clip.w > 0.0 && hidden(centre - radiusPixels, centre + radiusPixels, windowDepth(clip));
  clip.xy += corner * radiusPixels / halfViewport * clip.w;
  gl_Position = gone ? kDropped : clip;
  v_circle = uvec4(floatBitsToUint(centre), floatBitsToUint(radiusPixels), color);
#endif
#endif
}
)";

const char* kParticleFragment = R"(
#if SHAPE <= 2
flat in uvec4 v_circle;
#elif SHAPE == 3
in vec2 v_uv;
flat in uint v_color;
#else
in vec2 v_stroke;
flat in uvec4 v_capsule;
#endif
uniform float u_minAlpha;  // strokes: fragments fainter than this are left out (the depth pass)
out vec4 o_color;
void main() {
#if SHAPE == 4
  vec3 color = unpackUnorm4x8(v_capsule.x).rgb;
  float radius = uintBitsToFloat(v_capsule.y), len = uintBitsToFloat(v_capsule.z);
  float along = v_stroke.x;
  float dx = along < 0.0 ? along : max(along - len, 0.0);
  if (dx * dx + v_stroke.y * v_stroke.y > radius * radius) discard;
  // Fade toward the tail: the older the position, the fainter (a temporal antialias).
  float age = len > 0.0 ? clamp(along / len, 0.0, 1.0) : 1.0;
  float alpha = mix(0.12, 1.0, age);
  if (alpha < u_minAlpha) discard;
  o_color = vec4(color, alpha);
#else
#if SHAPE == 3
  vec2 uv = v_uv;
  vec3 color = unpackUnorm4x8(v_color).rgb;
#else
  vec2 uv = (gl_FragCoord.xy - uintBitsToFloat(v_circle.xy)) / uintBitsToFloat(v_circle.z);
  vec3 color = unpackUnorm4x8(v_circle.w).rgb;
#endif
  float r2 = dot(uv, uv);
  if (r2 > 1.0) discard;
  // A darker rim keeps particles readable over surfaces of any brightness.
  o_color = vec4(color * (r2 > 0.6 ? 0.6 : 1.0), 1.0);
#endif
}
)";
}  // namespace

ParticlePass::ParticlePass() {
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &instances_);
}

ParticlePass::~ParticlePass() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteBuffers(1, &instances_);
}

void ParticlePass::draw(const CameraView& view, ParticleShape shape,
                        const std::vector<ParticleInstance>& instances, float depthBias,
                        const OcclusionTiles* occluders, bool strokeDepth) {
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
  const bool occlusion = occluders != nullptr;
  auto& slot = programs_[int(shape) + (occlusion ? kShapeCount : 0)];
  if (!slot) {
    // One program per shape and occlusion test, compiled on first use: each is branch-free.
    const std::string header = glslHeader({{"SHAPE", std::to_string(int(shape))},
                                           {"OCCLUSION", occlusion ? "1" : "0"},
                                           {"TILE", std::to_string(OcclusionTiles::kTile) + ".0"}});
    slot = std::make_unique<GlProgram>("particle pass (" + particleShapeName(shape) + ")",
                                       (header + kParticleVertex).c_str(), (header + kParticleFragment).c_str());
  }
  const GlProgram& program = *slot;
  if (occlusion) glBindTextureUnit(0, occluders->texture());
  program.use();
  program.set("u_viewFromWorld", view.viewFromWorld);
  program.set("u_clipFromView", view.clipFromView);
  program.set("u_viewport", Vec2f(float(view.width), float(view.height)));
  program.set("u_depthBias", depthBias);
  program.set("u_minAlpha", 0.0f);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, instances_);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(3 * instances.size()));
  if (stroke && strokeDepth) {
    // Depth only, of the stroke's opaque half: the blended colour above stays as it is.
    glDisable(GL_BLEND);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_TRUE);
    program.set("u_minAlpha", 0.5f);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(3 * instances.size()));
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  }
  glBindVertexArray(0);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

}  // namespace kinvis
