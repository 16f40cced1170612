#include "kinvis/render/volume_pass.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace kinvis {
namespace {

const char* kVertex = R"(#version 450 core
void main() {  // one triangle covering the screen
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

// The fragment shader, compiled per option: without the particle layer (KINVIS_PARTICLES 0, the
// plain DVR, so a volume without particles costs nothing more) or with it; with gradient shading
// (KINVIS_SHADING) or without.
const char* kFragmentBody = R"(
uniform sampler3D u_volume;
uniform sampler1D u_tf;
uniform sampler2D u_depth;
uniform sampler3D u_bricks;  // 1 where the TF gives some opacity inside the brick (empty-space skipping)
uniform sampler3D u_macro;   // the same for blocks of MACRO^3 bricks: long empty stretches in few steps
uniform vec3 u_dims;         // samples per axis
uniform vec3 u_occupiedLo, u_occupiedHi;  // texture-space box of the occupied bricks: rays start and end in it
uniform float u_brick;       // voxels per brick edge
uniform mat4 u_worldFromClip;
uniform mat4 u_texFromWorld;
uniform vec2 u_viewport;
uniform vec3 u_light;      // toward the light, world
uniform sampler3D u_normals;  // world gradient direction per voxel
uniform float u_step;      // world units
uniform float u_refStep;   // world units the TF opacity is given for
uniform float u_opacityScale;
uniform float u_ambient, u_diffuse, u_specular, u_shininess;
#if KINVIS_PARTICLES
uniform sampler3D u_particleTex;   // splatted particles, R8
uniform sampler1D u_ptf;           // particle TF over the value range, 256 entries
uniform mat4 u_particleTexFromVolumeTex;
uniform vec3 u_particleColor;
uniform float u_particleOpacity;
#endif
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
#if KINVIS_PARTICLES
  vec3 pa = (u_particleTexFromVolumeTex * vec4(ta, 1.0)).xyz;  // the ray in particle texture space
  vec3 pd = mat3(u_particleTexFromVolumeTex) * td;
#endif
  vec3 inv = 1.0 / td;
  vec3 t0 = (u_occupiedLo - ta) * inv, t1 = (u_occupiedHi - ta) * inv;
  vec3 tmin = min(t0, t1), tmax = max(t0, t1);
  float tNear = max(max(tmin.x, tmin.y), max(tmin.z, 0.0));
  float tFar = min(min(min(tmax.x, tmax.y), tmax.z), tStop);
  if (tNear >= tFar) discard;
  vec3 toEye = -dir;
  vec4 acc = vec4(0.0);
  float expo = u_step / u_refStep;
  ivec3 brickMax = ivec3(textureSize(u_bricks, 0)) - 1;
  float t = tNear;
  for (int guard = 0; guard < 65536 && t < tFar; ++guard) {
    vec3 p = ta + t * td;
    vec3 voxel = p * u_dims - 0.5;
    ivec3 b = clamp(ivec3(floor(voxel / u_brick)), ivec3(0), brickMax);
    ivec3 m = b / MACRO;
    bool emptyBlock = texelFetch(u_macro, m, 0).r < 0.5;
    if (emptyBlock || texelFetch(u_bricks, b, 0).r < 0.5) {
      // An empty block of bricks, or an empty brick: jump to where the ray leaves it.
      ivec3 first = emptyBlock ? m * MACRO : b, end = emptyBlock ? (m + 1) * MACRO : b + 1;
      vec3 lo = (vec3(first) * u_brick + 0.5) / u_dims, hi = (vec3(end) * u_brick + 0.5) / u_dims;
      vec3 exitT = (mix(lo, hi, step(0.0, td)) - ta) * inv;
      t = max(min(min(exitT.x, exitT.y), exitT.z), t) + 0.01 * u_step;
      continue;
    }
    float len = min(u_step, tFar - t);  // the last step ends at the stop depth
#if KINVIS_PARTICLES
    vec3 q = pa + t * pd;
#endif
    t += u_step;
    float value = texture(u_volume, p).r;
    vec4 c = texture(u_tf, value);
    float alphaVoxel = clamp(c.a * u_opacityScale, 0.0, 1.0);
#if KINVIS_PARTICLES
    // Fig. 13's second layer: particle texel x PTF(scalar here) x opacity. The PTF table is read at
    // texel centres (entry i <-> value i / 255), as the brick occupancy assumes.
    float alphaParticleVoxel = 0.0;
    if (all(greaterThanEqual(q, vec3(0.0))) && all(lessThanEqual(q, vec3(1.0))))
      alphaParticleVoxel = clamp(texture(u_particleTex, q).r * texture(u_ptf, (value * 255.0 + 0.5) / 256.0).r *
                                 u_particleOpacity, 0.0, 1.0);
    if (alphaVoxel <= 0.001 && alphaParticleVoxel <= 0.001) continue;  // empty: no shading, no compositing
    if (alphaVoxel <= 0.001) alphaVoxel = 0.0;  // as without particles, such DVR samples add nothing
    float alphaP = 0.0;
    if (alphaParticleVoxel > 0.001) alphaP = 1.0 - pow(1.0 - min(alphaParticleVoxel, 0.9999), expo * len / u_step);
    vec3 colP = u_particleColor;
#else
    if (alphaVoxel <= 0.001) continue;  // empty sample: no shading, no compositing
#endif
    float alpha = 1.0 - pow(1.0 - min(alphaVoxel, 0.9999), expo * len / u_step);  // opacity correction
    vec3 col = c.rgb;
    if (KINVIS_SHADING) {
      vec4 gn = texture(u_normals, p);  // unit world gradient * 0.5 + 0.5, precomputed
      vec3 g = gn.xyz * 2.0 - 1.0;
      float gl = length(g);
      if (gl > 0.05) {
        vec3 n = g / gl;
        if (dot(n, toEye) < 0.0) n = -n;  // two-sided
        float nl = max(dot(n, u_light), 0.0);
        vec3 h = normalize(u_light + toEye);
        float lit = u_ambient + u_diffuse * nl;
        vec3 highlight = vec3(u_specular * pow(max(dot(n, h), 0.0), u_shininess));
        col = col * lit + highlight;
#if KINVIS_PARTICLES
        colP = colP * lit + highlight;  // particles take the same gradient lighting (Fig. 13)
#endif
      }
    }
#if KINVIS_PARTICLES
    // One ray march composites both layers front to back, the particle over the tissue at the same
    // sample. Fig. 13's two passes do the same per slice (the particle pass is blended onto each
    // slice right after that slice's DVR), so tissue in front still hides particles behind it;
    // two whole images laid one over the other would not.
    vec3 rgb = alphaP * min(colP, vec3(1.0)) + (1.0 - alphaP) * alpha * min(col, vec3(1.0));
    float a = alphaP + (1.0 - alphaP) * alpha;
    acc.rgb += (1.0 - acc.a) * rgb;
    acc.a += (1.0 - acc.a) * a;
#else
    acc.rgb += (1.0 - acc.a) * alpha * min(col, vec3(1.0));
    acc.a += (1.0 - acc.a) * alpha;
#endif
    if (acc.a > 0.99) break;  // early ray termination
  }
  o_color = acc;  // premultiplied: blended with ONE, ONE_MINUS_SRC_ALPHA over what is there
}
)";

std::string fragmentSource(bool particles, bool shading, int macro) {
  return glslHeader({{"KINVIS_PARTICLES", particles ? "1" : "0"},
                     {"KINVIS_SHADING", shading ? "true" : "false"},
                     {"MACRO", std::to_string(macro)}}) +
         kFragmentBody;
}

}  // namespace

VolumePass::VolumePass(const ScalarVolume& volume, const TransferFunction& tf) {
  program(false, true);  // the usual one: a shader error shows at once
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
  // Value range of every brick, one voxel of overlap for trilinear filtering.
  dims_ = d.cast<float>();
  for (int a = 0; a < 3; ++a) brickDims_[a] = std::max(1, (d[a] - 1 + kBrick - 1) / kBrick);
  const size_t nb = size_t(brickDims_.prod());
  brickMin_.assign(nb, 65535);
  brickMax_.assign(nb, 0);
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const uint16_t t = texels[volume.linear(i, j, k)];
        // A voxel on a brick boundary belongs to the bricks on both sides.
        const int i0 = std::max(0, (i - 1) / kBrick), i1 = std::min(brickDims_.x() - 1, i / kBrick);
        const int j0 = std::max(0, (j - 1) / kBrick), j1 = std::min(brickDims_.y() - 1, j / kBrick);
        const int k0 = std::max(0, (k - 1) / kBrick), k1 = std::min(brickDims_.z() - 1, k / kBrick);
        for (int bk = k0; bk <= k1; ++bk)
          for (int bj = j0; bj <= j1; ++bj)
            for (int bi = i0; bi <= i1; ++bi) {
              const size_t b = (size_t(bk) * brickDims_.y() + bj) * brickDims_.x() + bi;
              brickMin_[b] = std::min(brickMin_[b], t);
              brickMax_[b] = std::max(brickMax_[b], t);
            }
      }
  glCreateTextures(GL_TEXTURE_3D, 1, &bricks_);
  glTextureStorage3D(bricks_, 1, GL_R8, brickDims_.x(), brickDims_.y(), brickDims_.z());
  glTextureParameteri(bricks_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(bricks_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  macroDims_ = (brickDims_ + Vec3i::Constant(kMacro - 1)) / kMacro;
  glCreateTextures(GL_TEXTURE_3D, 1, &macro_);
  glTextureStorage3D(macro_, 1, GL_R8, macroDims_.x(), macroDims_.y(), macroDims_.z());
  glTextureParameteri(macro_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(macro_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  // tex = (index + 0.5) / dims, index = S^-1 D^T (world - origin).
  const Mat3d indexFromWorld = (volume.direction * volume.spacing.asDiagonal()).inverse();
  const Vec3d invDims = d.cast<double>().cwiseInverse();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = invDims.asDiagonal() * indexFromWorld;
  m.topRightCorner<3, 1>() = -(invDims.asDiagonal() * indexFromWorld * volume.origin) + 0.5 * invDims;
  texFromWorld_ = m.cast<float>();
  // Unit world-frame gradient per voxel (central differences), so shading costs one fetch.
  {
    const Mat3f M = (volume.direction * volume.spacing.cwiseInverse().asDiagonal()).cast<float>();
    std::vector<uint8_t> normals(4 * volume.voxelCount());
#pragma omp parallel for schedule(static)
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          const auto at = [&](int x, int y, int z) {
            return volume.at(std::clamp(x, 0, d.x() - 1), std::clamp(y, 0, d.y() - 1), std::clamp(z, 0, d.z() - 1));
          };
          const Vec3f gi(at(i + 1, j, k) - at(i - 1, j, k), at(i, j + 1, k) - at(i, j - 1, k),
                         at(i, j, k + 1) - at(i, j, k - 1));
          const Vec3f gw = M * gi;
          const float len = gw.norm();
          const Vec3f n = len > 0 ? Vec3f(gw / len) : Vec3f::Zero();
          uint8_t* o = &normals[4 * volume.linear(i, j, k)];
          for (int c = 0; c < 3; ++c) o[c] = uint8_t(std::lround((n[c] * 0.5f + 0.5f) * 255));
          o[3] = 255;
        }
    glCreateTextures(GL_TEXTURE_3D, 1, &normals_);
    glTextureStorage3D(normals_, 1, GL_RGBA8, d.x(), d.y(), d.z());
    glTextureSubImage3D(normals_, 0, 0, 0, 0, d.x(), d.y(), d.z(), GL_RGBA, GL_UNSIGNED_BYTE, normals.data());
    for (GLenum p : {GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER}) glTextureParameteri(normals_, p, GL_LINEAR);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      glTextureParameteri(normals_, w, GL_CLAMP_TO_EDGE);
  }
  minSpacing_ = float(volume.minSpacing());
  glCreateTextures(GL_TEXTURE_1D, 1, &tf_);
  glTextureStorage1D(tf_, 1, GL_RGBA8, 256);
  glTextureParameteri(tf_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(tf_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tf_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glCreateTextures(GL_TEXTURE_1D, 1, &ptf_);
  glTextureStorage1D(ptf_, 1, GL_R8, 256);
  glTextureParameteri(ptf_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(ptf_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(ptf_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  ptfTable_.assign(256, 0);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage1D(ptf_, 0, 0, 256, GL_RED, GL_UNSIGNED_BYTE, ptfTable_.data());
  setTransferFunction(tf);
}

VolumePass::~VolumePass() {
  glDeleteVertexArrays(1, &vao_);
  glDeleteTextures(1, &volume_);
  glDeleteTextures(1, &tf_);
  glDeleteTextures(1, &bricks_);
  glDeleteTextures(1, &macro_);
  glDeleteTextures(1, &normals_);
  glDeleteTextures(1, &ptf_);
}

void VolumePass::setTransferFunction(const TransferFunction& tf) {
  const TransferFunction abs = tf.resolve(lo_, hi_);
  std::vector<uint8_t> table(256 * 4);
  for (int i = 0; i < 256; ++i) {
    const Vec4f c = abs.at(lo_ + (hi_ - lo_) * (i / 255.0));
    for (int k = 0; k < 4; ++k) table[4 * i + k] = uint8_t(std::lround(std::clamp(c[k], 0.f, 1.f) * 255));
  }
  glTextureSubImage1D(tf_, 0, 0, 256, GL_RGBA, GL_UNSIGNED_BYTE, table.data());
  tfAlpha_.resize(256);
  for (int i = 0; i < 256; ++i) tfAlpha_[i] = table[4 * i + 3];
  uploadBrickOccupancy();
}

void VolumePass::setParticleVolume(GLuint texture3d, const ParticleVolumeGrid& grid) {
  const bool changed = (texture3d != 0) != (particleTex_ != 0);
  particleTex_ = texture3d;
  // particle tex = ((world - origin) / voxelSize + 0.5) / dims, world = volume tex mapped back.
  const Vec3f scale = (grid.voxelSize * grid.dims.cast<float>()).cwiseInverse();
  Mat4f particleTexFromWorld = Mat4f::Identity();
  particleTexFromWorld.topLeftCorner<3, 3>() = scale.asDiagonal();
  particleTexFromWorld.topRightCorner<3, 1>() =
      -scale.cwiseProduct(grid.origin) + 0.5f * grid.dims.cast<float>().cwiseInverse();
  particleTexFromVolumeTex_ = particleTexFromWorld * texFromWorld_.inverse();
  if (changed) uploadBrickOccupancy();  // the PTF counts for skipping only while particles show
}

void VolumePass::setParticleTransferFunction(const ParticleTransferFunction& ptf) {
  // Entry i is the largest weight within half an entry of its scalar, so a PTF peak narrower than
  // the table (an `--iso` PTF) still admits the values around it.
  const double h = (hi_ - lo_) / 255.0;
  for (int i = 0; i < 256; ++i) {
    const double a = lo_ + h * (i - 0.5), b = lo_ + h * (i + 0.5);
    double w = std::max(ptf.at(std::max(a, double(lo_))), ptf.at(std::min(b, double(hi_))));
    for (double x : ptf.scalars())
      if (x >= a && x <= b) w = std::max(w, ptf.at(x));
    ptfTable_[i] = uint8_t(std::lround(std::clamp(w, 0.0, 1.0) * 255));
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage1D(ptf_, 0, 0, 256, GL_RED, GL_UNSIGNED_BYTE, ptfTable_.data());
  uploadBrickOccupancy();
}

void VolumePass::uploadBrickOccupancy() {
  // A brick is skipped only when neither the TF (opacity) nor, while particles show, the PTF
  // admits any table entry in the brick's value range.
  std::vector<int> opaqueBelow(257, 0);
  for (int i = 0; i < 256; ++i)
    opaqueBelow[i + 1] = opaqueBelow[i] + (tfAlpha_[i] > 0 || (particleTex_ != 0 && ptfTable_[i] > 0) ? 1 : 0);
  std::vector<uint8_t> occupied(brickMin_.size());
  std::vector<uint8_t> macro(size_t(macroDims_.prod()), 0);
  Vec3i first = brickDims_, last(-1, -1, -1);
  for (size_t b = 0; b < occupied.size(); ++b) {
    const int lo = std::clamp(int(brickMin_[b]) * 255 / 65535, 0, 255);
    const int hi = std::clamp((int(brickMax_[b]) * 255 + 65534) / 65535, 0, 255);
    occupied[b] = brickMin_[b] <= brickMax_[b] && opaqueBelow[hi + 1] - opaqueBelow[lo] > 0 ? 255 : 0;
    if (!occupied[b]) continue;
    const Vec3i at(int(b % brickDims_.x()), int(b / brickDims_.x() % brickDims_.y()),
                   int(b / (size_t(brickDims_.x()) * brickDims_.y())));
    first = first.cwiseMin(at), last = last.cwiseMax(at);
    const Vec3i m = at / kMacro;
    macro[(size_t(m.z()) * macroDims_.y() + m.y()) * macroDims_.x() + m.x()] = 255;
  }
  // Rays are clipped to the box of the occupied bricks (the shader's brick extents); with none,
  // an empty box, so no ray starts.
  if (last.x() < 0) {
    occupiedLo_ = Vec3f::Ones(), occupiedHi_ = Vec3f::Zero();
  } else {
    occupiedLo_ = ((first * kBrick).cast<float>() + Vec3f::Constant(0.5f)).cwiseQuotient(dims_).cwiseMax(0.0f);
    occupiedHi_ = (((last + Vec3i::Ones()) * kBrick).cast<float>() + Vec3f::Constant(0.5f))
                      .cwiseQuotient(dims_)
                      .cwiseMin(1.0f);
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage3D(bricks_, 0, 0, 0, 0, brickDims_.x(), brickDims_.y(), brickDims_.z(), GL_RED,
                      GL_UNSIGNED_BYTE, occupied.data());
  glTextureSubImage3D(macro_, 0, 0, 0, 0, macroDims_.x(), macroDims_.y(), macroDims_.z(), GL_RED,
                      GL_UNSIGNED_BYTE, macro.data());
}

const GlProgram& VolumePass::program(bool particles, bool shading) {
  auto& program = programs_[(particles ? 1 : 0) + (shading ? 2 : 0)];
  if (!program)
    program = std::make_unique<GlProgram>(particles ? "volume pass with particles" : "volume pass", kVertex,
                                          fragmentSource(particles, shading, kMacro).c_str());
  return *program;
}

void VolumePass::draw(const CameraView& view, const VolumeStyle& style) {
  // The rays stop at the depth of what is drawn already (particles, opaque geometry).
  depth_.copyFromBound(view.width, view.height);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  const GlProgram& program = this->program(particleTex_ != 0, style.shading);
  program.use();
  const Mat4f worldFromClip = view.clipFromWorld().inverse();
  program.set("u_worldFromClip", worldFromClip);
  program.set("u_texFromWorld", texFromWorld_);
  program.set("u_viewport", Vec2f(float(view.width), float(view.height)));
  program.set("u_light", view.lightDirWorld);
  program.set("u_step", std::max(0.05f, style.stepVoxels) * minSpacing_);
  program.set("u_refStep", minSpacing_);
  program.set("u_opacityScale", style.opacityScale);
  program.set("u_ambient", style.ambient);
  program.set("u_diffuse", style.diffuse);
  program.set("u_specular", style.specular);
  program.set("u_shininess", style.shininess);
  program.set("u_volume", 0);
  program.set("u_tf", 1);
  program.set("u_depth", 2);
  program.set("u_bricks", 3);
  program.set("u_macro", 7);
  program.set("u_normals", 4);
  program.set("u_dims", dims_);
  program.set("u_occupiedLo", occupiedLo_);
  program.set("u_occupiedHi", occupiedHi_);
  program.set("u_brick", float(kBrick));
  program.set("u_particleTex", 5);
  program.set("u_ptf", 6);
  program.set("u_particleTexFromVolumeTex", particleTexFromVolumeTex_);
  program.set("u_particleColor", style.particleColor);
  program.set("u_particleOpacity", style.particleOpacity);
  glBindTextureUnit(0, volume_);
  glBindTextureUnit(1, tf_);
  glBindTextureUnit(2, depth_.texture());
  glBindTextureUnit(3, bricks_);
  glBindTextureUnit(7, macro_);
  glBindTextureUnit(4, normals_);
  glBindTextureUnit(5, particleTex_);
  glBindTextureUnit(6, ptf_);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
}

}  // namespace kinvis
