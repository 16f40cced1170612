#include "kinvis/render/volume_pass.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace kinvis {
namespace {

const char* kVertex = R"(#version 450 core
void main() {  // one triangle covering the screen
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

const char* kFragment = R"(#version 450 core
uniform sampler3D u_volume;
uniform sampler1D u_tf;
uniform sampler2D u_depth;
uniform mat4 u_worldFromClip;
uniform mat4 u_texFromWorld;
uniform vec2 u_viewport;
uniform vec3 u_light;      // toward the light, world
uniform vec3 u_texel;      // 1 / dims
uniform float u_step;      // world units
uniform float u_refStep;   // world units the TF opacity is given for
uniform float u_opacityScale;
uniform int u_shading;
uniform float u_ambient, u_diffuse, u_specular, u_shininess;
out vec4 o_color;

void main() {
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  float depth = texelFetch(u_depth, ivec2(gl_FragCoord.xy), 0).r;
  vec4 a = u_worldFromClip * vec4(ndc, -1.0, 1.0);
  vec4 b = u_worldFromClip * vec4(ndc, 2.0 * depth - 1.0, 1.0);
  a /= a.w;
  b /= b.w;
  vec3 dir = b.xyz - a.xyz;
  float tStop = length(dir);
  dir /= tStop;
  vec3 ta = (u_texFromWorld * vec4(a.xyz, 1.0)).xyz;
  vec3 td = mat3(u_texFromWorld) * dir;
  vec3 inv = 1.0 / td;
  vec3 t0 = (vec3(0.0) - ta) * inv, t1 = (vec3(1.0) - ta) * inv;
  vec3 tmin = min(t0, t1), tmax = max(t0, t1);
  float tNear = max(max(tmin.x, tmin.y), max(tmin.z, 0.0));
  float tFar = min(min(min(tmax.x, tmax.y), tmax.z), tStop);
  if (tNear >= tFar) discard;
  vec3 toEye = -dir;
  mat3 gradWorldFromTex = transpose(mat3(u_texFromWorld));
  vec4 acc = vec4(0.0);
  float expo = u_step / u_refStep;
  for (float t = tNear; t < tFar; t += u_step) {
    float len = min(u_step, tFar - t);  // the last step ends at the stop depth
    vec3 p = ta + t * td;
    vec4 c = texture(u_tf, texture(u_volume, p).r);
    float alphaVoxel = clamp(c.a * u_opacityScale, 0.0, 1.0);
    if (alphaVoxel <= 0.001) continue;  // empty sample: no shading, no compositing
    float alpha = 1.0 - pow(1.0 - min(alphaVoxel, 0.9999), expo * len / u_step);  // opacity correction
    vec3 col = c.rgb;
    if (u_shading != 0) {
      vec3 g = vec3(texture(u_volume, p + vec3(u_texel.x, 0, 0)).r - texture(u_volume, p - vec3(u_texel.x, 0, 0)).r,
                    texture(u_volume, p + vec3(0, u_texel.y, 0)).r - texture(u_volume, p - vec3(0, u_texel.y, 0)).r,
                    texture(u_volume, p + vec3(0, 0, u_texel.z)).r - texture(u_volume, p - vec3(0, 0, u_texel.z)).r);
      g = gradWorldFromTex * (g / (2.0 * u_texel));
      float gl = length(g);
      if (gl > 1e-6) {
        vec3 n = g / gl;
        if (dot(n, toEye) < 0.0) n = -n;  // two-sided
        float nl = max(dot(n, u_light), 0.0);
        vec3 h = normalize(u_light + toEye);
        col = col * (u_ambient + u_diffuse * nl) + vec3(u_specular * pow(max(dot(n, h), 0.0), u_shininess));
      }
    }
    acc.rgb += (1.0 - acc.a) * alpha * min(col, vec3(1.0));
    acc.a += (1.0 - acc.a) * alpha;
    if (acc.a > 0.99) break;  // early ray termination
  }
  o_color = acc;  // premultiplied: blended with ONE, ONE_MINUS_SRC_ALPHA over what is there
}
)";

}  // namespace

VolumePass::VolumePass(const ScalarVolume& volume, const TransferFunction& tf) {
  program_ = std::make_unique<GlProgram>("volume pass", kVertex, kFragment);
  glCreateVertexArrays(1, &vao_);
  const auto [lo, hi] = volume.valueRange();
  lo_ = lo, hi_ = hi > lo ? hi : lo + 1;
  const Vec3i d = volume.dims;
  std::vector<uint16_t> texels(volume.voxelCount());
  const float s = 65535.0f / (hi_ - lo_);
  for (size_t i = 0; i < texels.size(); ++i)
    texels[i] = uint16_t(std::clamp((volume.values[i] - lo_) * s + 0.5f, 0.0f, 65535.0f));
  glCreateTextures(GL_TEXTURE_3D, 1, &volume_);
  glTextureStorage3D(volume_, 1, GL_R16, d.x(), d.y(), d.z());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage3D(volume_, 0, 0, 0, 0, d.x(), d.y(), d.z(), GL_RED, GL_UNSIGNED_SHORT, texels.data());
  glTextureParameteri(volume_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(volume_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTextureParameteri(volume_, w, GL_CLAMP_TO_EDGE);
  // tex = (index + 0.5) / dims, index = S^-1 D^T (world - origin).
  const Mat3d indexFromWorld = (volume.direction * volume.spacing.asDiagonal()).inverse();
  const Vec3d invDims = d.cast<double>().cwiseInverse();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = invDims.asDiagonal() * indexFromWorld;
  m.topRightCorner<3, 1>() = -(invDims.asDiagonal() * indexFromWorld * volume.origin) + 0.5 * invDims;
  texFromWorld_ = m.cast<float>();
  texel_ = invDims.cast<float>();
  minSpacing_ = float(volume.minSpacing());
  glCreateTextures(GL_TEXTURE_1D, 1, &tf_);
  glTextureStorage1D(tf_, 1, GL_RGBA8, 256);
  glTextureParameteri(tf_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(tf_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tf_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  setTransferFunction(tf);
}

VolumePass::~VolumePass() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteTextures(1, &volume_);
  glDeleteTextures(1, &tf_);
  if (depthTex_) glDeleteTextures(1, &depthTex_);
  if (depthFbo_) glDeleteFramebuffers(1, &depthFbo_);
}

void VolumePass::setTransferFunction(const TransferFunction& tf) {
  const TransferFunction abs = tf.resolve(lo_, hi_);
  std::vector<uint8_t> table(256 * 4);
  for (int i = 0; i < 256; ++i) {
    const Vec4f c = abs.at(lo_ + (hi_ - lo_) * (i / 255.0));
    for (int k = 0; k < 4; ++k) table[4 * i + k] = uint8_t(std::lround(std::clamp(c[k], 0.f, 1.f) * 255));
  }
  glTextureSubImage1D(tf_, 0, 0, 256, GL_RGBA, GL_UNSIGNED_BYTE, table.data());
}

void VolumePass::ensureDepthCopy(int width, int height) {
  if (depthTex_ && width == depthW_ && height == depthH_) return;
  if (depthTex_) glDeleteTextures(1, &depthTex_);
  if (depthFbo_) glDeleteFramebuffers(1, &depthFbo_);
  glCreateTextures(GL_TEXTURE_2D, 1, &depthTex_);
  glTextureStorage2D(depthTex_, 1, GL_DEPTH_COMPONENT24, width, height);
  glTextureParameteri(depthTex_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(depthTex_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glCreateFramebuffers(1, &depthFbo_);
  glNamedFramebufferTexture(depthFbo_, GL_DEPTH_ATTACHMENT, depthTex_, 0);
  depthW_ = width, depthH_ = height;
}

void VolumePass::draw(const CameraView& view, const VolumeStyle& style) {
  GLint target = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  ensureDepthCopy(view.width, view.height);
  // The rays stop at the depth of what is drawn already (particles, opaque geometry).
  glBlitNamedFramebuffer(GLuint(target), depthFbo_, 0, 0, view.width, view.height, 0, 0, view.width,
                         view.height, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  program_->use();
  const Mat4f worldFromClip = view.clipFromWorld().inverse();
  program_->set("u_worldFromClip", worldFromClip);
  program_->set("u_texFromWorld", texFromWorld_);
  program_->set("u_viewport", Vec2f(float(view.width), float(view.height)));
  program_->set("u_light", view.lightDirWorld);
  program_->set("u_texel", texel_);
  program_->set("u_step", std::max(0.05f, style.stepVoxels) * minSpacing_);
  program_->set("u_refStep", minSpacing_);
  program_->set("u_opacityScale", style.opacityScale);
  program_->set("u_shading", style.shading ? 1 : 0);
  program_->set("u_ambient", style.ambient);
  program_->set("u_diffuse", style.diffuse);
  program_->set("u_specular", style.specular);
  program_->set("u_shininess", style.shininess);
  program_->set("u_volume", 0);
  program_->set("u_tf", 1);
  program_->set("u_depth", 2);
  glBindTextureUnit(0, volume_);
  glBindTextureUnit(1, tf_);
  glBindTextureUnit(2, depthTex_);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
}

}  // namespace kinvis
