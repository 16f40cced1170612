#include "kinvis/render/volume_pass.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <stdexcept>
#include <vector>

namespace kinvis {
namespace {

const char* kVolumeVertex = R"(#version 450 core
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
uniform sampler1D u_preint;  // cumulative extinction K(s) (a) and colour-weighted extinction (rgb)
uniform sampler1D u_preintS; // cumulative scalar-weighted extinction: where in a segment the opacity lies
uniform sampler2D u_depth;
uniform sampler3D u_bricks;  // 1 where the TF gives some opacity inside the brick (empty-space skipping)
uniform sampler3D u_macro;   // the same for blocks of MACRO^3 bricks: long empty stretches in few steps
uniform vec3 u_dims;         // samples per axis
uniform vec3 u_occupiedLo, u_occupiedHi;  // texture-space box of the occupied bricks: rays start and end in it
#if KINVIS_COUNT
// Work counted for VolumePass::setCountWork (tests, measurements): rays that entered the march and
// volume samples they took. One atomic add per ray, and only in this variant of the shader.
layout(std430, binding = 0) buffer Work { uint rays; uint samples; } u_work;
#define COUNT_SAMPLE() (++samplesTaken)
#else
#define COUNT_SAMPLE()
#endif
uniform float u_brick;       // voxels per brick edge
uniform mat4 u_worldFromClip;
uniform mat4 u_texFromWorld;
uniform vec2 u_viewport;
uniform vec3 u_light;      // toward the light, world
uniform sampler3D u_normals;  // world gradient direction per voxel
uniform float u_step;      // world units
uniform float u_tolerance; // world units the rays stop short of drawn particles, along the normal
uniform float u_jitter;    // 1: per-pixel ray offsets (fixed over frames), 0: none
uniform float u_ambient, u_diffuse, u_specular, u_shininess;
#if KINVIS_PARTICLES
uniform sampler3D u_particleTex;   // splatted particles, R8
uniform sampler1D u_ptf;           // particle TF over the value range, 256 entries
uniform mat4 u_particleTexFromVolumeTex;
uniform vec3 u_particleColor;
uniform float u_particleOpacity;
uniform float u_particleRefStep;  // the particle grid's voxel: a particle's opacity is per its own voxels
uniform float u_particleReach;    // world units a splat reaches before its centre
uniform float u_refStep;
#endif
out vec4 o_color;

// The distance along the ray that covers the particle tolerance along the level set's normal at
// texture position p (grazing rays capped at 1/0.35; where there is no normal, along the ray).
float toleranceAlongNormal(vec3 p, vec3 dir) {
  vec3 g = texture(u_normals, p).xyz * 2.0 - 1.0;
  float gl = length(g);
  float cosine = gl > 0.05 ? abs(dot(g / gl, dir)) : 1.0;
  return u_tolerance / max(cosine, 0.35);
}

// Table coordinate of a normalised scalar: entry i holds K at s = i / (N - 1).
float tableCoord(float s) { return (s * (PREINT - 1.0) + 0.5) / PREINT; }

// Pre-integrated classification of one ray segment whose scalar runs linearly from sf to sb over
// `len` world units: extinction and emission integrated exactly over the TF between the two
// values, so a thin shell of the TF is never stepped over (no wood-grain rings at coarse steps).
// Returns the segment's colour (not premultiplied) and opacity.
vec4 classify(float sf, float sb, float len) {
  const float h = 0.5 / (PREINT - 1.0);
  float a = sf, b = sb;
  if (abs(sb - sf) < h) {  // (nearly) constant scalar: the extinction at the midpoint
    float m = 0.5 * (sf + sb);
    a = m - h, b = m + h;
  }
  vec4 kf = texture(u_preint, tableCoord(a)), kb = texture(u_preint, tableCoord(b));
  float kappa = (kb.a - kf.a) / (b - a);  // mean extinction over the segment, per world unit
  if (kappa <= 1e-6) return vec4(0.0);
  return vec4((kb.rgb - kf.rgb) / (kb.a - kf.a), 1.0 - exp(-kappa * len));
}

// The fraction of a segment at which its opacity is centred (where a thin shell is crossed):
// shading is taken there. Only for segments that are shaded, so it costs nothing elsewhere.
float opacityCentre(float sf, float sb) {
  if (abs(sb - sf) < 0.5 / (PREINT - 1.0)) return 0.5;
  float ka = texture(u_preint, tableCoord(sf)).a, kb = texture(u_preint, tableCoord(sb)).a;
  float centre = (texture(u_preintS, tableCoord(sb)).r - texture(u_preintS, tableCoord(sf)).r) / (kb - ka);
  return clamp((centre - sf) / (sb - sf), 0.0, 1.0);
}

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
  if (depth < 1.0) {
    // Something is drawn here (a particle): the ray stops short of it by the tolerance along the
    // level set's normal, so the translucent surface a particle lies on never covers it, while
    // material farther in front still does.
    tStop = max(tStop - toleranceAlongNormal(ta + tStop * td, dir), 0.0);
  }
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
  // Samples lie on one lattice per ray, t = (k + offset) * step from the near plane, whatever the
  // clipping and skipping: the picture does not depend on them. The offset varies per pixel
  // (interleaved gradient noise) and not over frames, so the lattice's rings become fine noise
  // that a video does not flicker with.
  float offset = u_jitter * fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
  vec3 toEye = -dir;
  vec3 halfway = normalize(u_light + toEye);
  vec4 acc = vec4(0.0);
  ivec3 brickMax = ivec3(textureSize(u_bricks, 0)) - 1;
  float t = (ceil(tNear / u_step - offset) + offset) * u_step;
  float tPrev = t - u_step;
  float sPrev = texture(u_volume, ta + tPrev * td).r;
#if KINVIS_COUNT
  uint samplesTaken = 1u;
#endif
  for (int guard = 0; guard < 65536 && tPrev < tFar; ++guard) {
    float tEnd = min(t, tFar);  // the last segment ends at the stop depth
    vec3 p = ta + tEnd * td;
    float s = texture(u_volume, p).r;
    COUNT_SAMPLE();
    vec4 c = classify(sPrev, s, tEnd - tPrev);
    float alpha = c.a;
    vec3 col = c.rgb;
#if KINVIS_PARTICLES
    // Fig. 13's second layer: particle texel x PTF(scalar there) x opacity, read ahead of the
    // sample by the tolerance along the level set's normal that rays stop short of drawn particles
    // (above), less the splat's reach before its centre (its radius and a texel of filtering): the
    // translucent surface a splat lies on never covers it, while material farther in front still
    // does. The PTF table is read at texel centres (entry i <-> value i / 255), as the brick
    // occupancy assumes.
    float tAhead = tEnd + max(toleranceAlongNormal(p, dir) - u_particleReach, 0.0);
    vec3 q = pa + tAhead * pd;
    float alphaParticleVoxel = 0.0;
    if (all(greaterThanEqual(q, vec3(0.0))) && all(lessThanEqual(q, vec3(1.0)))) {
      float texel = texture(u_particleTex, q).r;
      if (texel > 0.0)
        alphaParticleVoxel = clamp(texel * texture(u_ptf, (texture(u_volume, ta + tAhead * td).r * 255.0 + 0.5) / 256.0).r *
                                   u_particleOpacity, 0.0, 1.0);
    }
    float alphaP = 0.0;
    if (alphaParticleVoxel > 0.001)
      alphaP = 1.0 - pow(1.0 - min(alphaParticleVoxel, 0.9999), (tEnd - tPrev) / u_particleRefStep);
    vec3 colP = u_particleColor;
    if (alpha > 0.0005 || alphaP > 0.0) {
#else
    if (alpha > 0.0005) {
#endif
      if (KINVIS_SHADING) {
        float where = alpha > 0.0005 ? opacityCentre(sPrev, s) : 1.0;
        vec3 g = texture(u_normals, ta + mix(tPrev, tEnd, where) * td).xyz * 2.0 - 1.0;  // unit gradient * 0.5 + 0.5
        float gl = length(g);
        if (gl > 0.05) {
          vec3 n = g / gl;
          if (dot(n, toEye) < 0.0) n = -n;  // two-sided
          float lit = u_ambient + u_diffuse * max(dot(n, u_light), 0.0);
          vec3 highlight = vec3(u_specular * pow(max(dot(n, halfway), 0.0), u_shininess));
          col = col * lit + highlight;
#if KINVIS_PARTICLES
          colP = colP * lit + highlight;  // particles take the same gradient lighting (Fig. 13)
#endif
        }
      }
#if KINVIS_PARTICLES
      // One ray march composites both layers front to back, the particle over the tissue at the
      // same sample. Fig. 13's two passes do the same per slice (the particle pass is blended onto
      // each slice right after that slice's DVR), so tissue in front still hides particles behind
      // it; two whole images laid one over the other would not.
      vec3 rgb = alphaP * min(colP, vec3(1.0)) + (1.0 - alphaP) * alpha * min(col, vec3(1.0));
      float aSeg = alphaP + (1.0 - alphaP) * alpha;
      acc.rgb += (1.0 - acc.a) * rgb;
      acc.a += (1.0 - acc.a) * aSeg;
#else
      acc.rgb += (1.0 - acc.a) * alpha * min(col, vec3(1.0));
      acc.a += (1.0 - acc.a) * alpha;
#endif
      if (acc.a > 0.99) break;  // early ray termination
    }
    if (tEnd >= tFar) break;
    vec3 voxel = p * u_dims - 0.5;
    ivec3 bi = clamp(ivec3(floor(voxel / u_brick)), ivec3(0), brickMax);
    ivec3 m = bi / MACRO;
    bool emptyBlock = texelFetch(u_macro, m, 0).r < 0.5;
    if (emptyBlock || texelFetch(u_bricks, bi, 0).r < 0.5) {
      // An empty block of bricks, or an empty brick: on to the first lattice point past it. The
      // segment that enters the next brick starts at the lattice point before that one.
      ivec3 first = emptyBlock ? m * MACRO : bi, end = emptyBlock ? (m + 1) * MACRO : bi + 1;
      vec3 lo = (vec3(first) * u_brick + 0.5) / u_dims, hi = (vec3(end) * u_brick + 0.5) / u_dims;
      vec3 exitT = (mix(lo, hi, step(0.0, td)) - ta) * inv;
      float exit = max(min(min(exitT.x, exitT.y), exitT.z), t);
      float next = (ceil(exit / u_step - offset) + offset) * u_step;
      if (next - u_step > t + 0.5 * u_step) {
        tPrev = next - u_step;
        sPrev = texture(u_volume, ta + tPrev * td).r;
        COUNT_SAMPLE();
      } else {
        tPrev = t;
        sPrev = s;
      }
      t = max(next, tPrev + u_step);
      continue;
    }
    tPrev = t;
    sPrev = s;
    t += u_step;
  }
#if KINVIS_COUNT
  atomicAdd(u_work.rays, 1u);
  atomicAdd(u_work.samples, samplesTaken);
#endif
  o_color = acc;  // premultiplied: blended with ONE, ONE_MINUS_SRC_ALPHA over what is there
}
)";

std::string fragmentSource(bool particles, bool shading, bool count, int macro, int preint) {
  return glslHeader({{"KINVIS_PARTICLES", particles ? "1" : "0"},
                     {"KINVIS_COUNT", count ? "1" : "0"},
                     {"KINVIS_SHADING", shading ? "true" : "false"},
                     {"MACRO", std::to_string(macro)},
                     {"PREINT", std::to_string(preint) + ".0"}}) +
         kFragmentBody;
}

/// Texels and unit normals of `n` samples (f, gx, gy, gz each, the gradient in the world frame):
/// the value as 16 bits, (f - lo) * scale rounded; the normal's components from [-1, 1] to bytes,
/// alpha 255; a zero gradient gives the zero normal. Plain loops over distinct arrays, so that the
/// compiler vectorises them (a 512^3 scan has 134 M samples).
void encodeSamples(const float* __restrict fg, size_t n, float lo, float scale, uint16_t* __restrict texels,
                   uint8_t* __restrict normals) {
  for (size_t q = 0; q < n; ++q) {
    const float* p = fg + 4 * q;
    texels[q] = uint16_t(std::clamp((p[0] - lo) * scale + 0.5f, 0.0f, 65535.0f));
    const float x = p[1], y = p[2], z = p[3];
    const float len = std::sqrt(x * x + y * y + z * z);
    const float inv = len > 0 ? 1.0f / len : 0.0f;
    uint8_t* o = normals + 4 * q;
    o[0] = uint8_t(std::clamp((x * inv * 0.5f + 0.5f) * 255.0f + 0.5f, 0.0f, 255.0f));
    o[1] = uint8_t(std::clamp((y * inv * 0.5f + 0.5f) * 255.0f + 0.5f, 0.0f, 255.0f));
    o[2] = uint8_t(std::clamp((z * inv * 0.5f + 0.5f) * 255.0f + 0.5f, 0.0f, 255.0f));
    o[3] = 255;
  }
}

}  // namespace

int VolumePass::textureStride(const Vec3i& dims, size_t textureBudgetBytes) {
  int stride = 1;
  const auto bytes = [&](int s) {
    size_t n = 1;
    for (int a = 0; a < 3; ++a) n *= size_t((dims[a] - 1) / s + 1);
    return n * kTextureBytesPerSample;
  };
  while (bytes(stride) > textureBudgetBytes && (dims.minCoeff() - 1) / (2 * stride) >= 1) stride *= 2;
  return stride;
}

VolumePass::VolumePass(const ScalarVolume& volume, const TransferFunction& tf, const VolumeFields* fields,
                       size_t textureBudgetBytes, size_t stagingBytes) {
  if (fields && fields->dims() != volume.dims)
    throw std::invalid_argument("VolumePass: the fields are not on the volume's grid");
  program(false, true, false);  // the usual one: a shader error shows at once
  glCreateVertexArrays(1, &vao_);
  const auto [lo, hi] = valueRangeOf(volume, fields);
  lo_ = lo, hi_ = hi > lo ? hi : lo + 1;
  // The textures' grid: every stride-th sample of the volume along each axis (1 unless the
  // textures would exceed their budget), placed as the volume is.
  stride_ = textureStride(volume.dims, textureBudgetBytes);
  const int st = stride_;
  ScalarVolume grid;
  grid.dims = (volume.dims - Vec3i::Ones()) / st + Vec3i::Ones();
  grid.spacing = volume.spacing * double(st);
  grid.origin = volume.origin;
  grid.direction = volume.direction;
  const Vec3i d = grid.dims;
  const auto texture3d = [&](GLuint& name, GLenum format) {
    glCreateTextures(GL_TEXTURE_3D, 1, &name);
    glTextureStorage3D(name, 1, format, d.x(), d.y(), d.z());
    for (GLenum p : {GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER}) glTextureParameteri(name, p, GL_LINEAR);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      glTextureParameteri(name, w, GL_CLAMP_TO_EDGE);
  };
  texture3d(volume_, GL_R16);
  texture3d(normals_, GL_RGBA8);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Value range of every brick, one voxel of overlap for trilinear filtering: a voxel on a brick
  // boundary belongs to the bricks on both sides, brick b holds voxels b kBrick .. (b + 1) kBrick.
  dims_ = d.cast<float>();
  for (int a = 0; a < 3; ++a) brickDims_[a] = std::max(1, (d[a] - 1 + kBrick - 1) / kBrick);
  brickMin_.assign(size_t(brickDims_.prod()), 65535);
  brickMax_.assign(brickMin_.size(), 0);

  // The textures are filled a slab of slices at a time: only one slab is ever staged here (the
  // driver holds the textures), and the slab's slices are a whole number of the sweep's boxes.
  const size_t slice = size_t(d.x()) * size_t(d.y());
  int slab = int(std::clamp<size_t>(stagingBytes / (kTextureBytesPerSample * slice), 1, size_t(d.z())));
  if (slab > VolumeFields::kSweepSlices) slab -= slab % VolumeFields::kSweepSlices;
  std::vector<uint16_t> texels(slice * size_t(slab));
  std::vector<uint8_t> normals(4 * texels.size());
  // The value over the range in 16 bits, and the unit world-frame gradient per voxel, so shading
  // costs one fetch.
  const float s = 65535.0f / (hi_ - lo_);
  const auto encode = [&](const float* fg, size_t n, size_t at) {
    encodeSamples(fg, n, lo_, s, &texels[at], &normals[4 * at]);
  };
  const auto local = [&](int i, int j, int k) { return (size_t(k) * size_t(d.y()) + size_t(j)) * size_t(d.x()) + size_t(i); };
  for (int c0 = 0; c0 < d.z(); c0 += slab) {
    const int c1 = std::min(d.z(), c0 + slab);
    if (fields) {
      // The value the TF classifies and the shading normal: the reconstructed field the particles
      // live on (docs/volumes.md "One field"), read once over the whole grid and not kept.
      fields->sweep(c0 * st, (c1 - 1) * st + 1, [&](const Vec3i& from, const Vec3i& to, const float* fg) {
        for (int k = from.z(); k < to.z(); ++k)
          for (int j = from.y(); j < to.y(); ++j) {
            if (st == 1) {  // every sample, in order along the row
              const size_t n = size_t(to.x() - from.x());
              encode(fg, n, local(from.x(), j, k - c0));
              fg += 4 * n;
              continue;
            }
            for (int i = from.x(); i < to.x(); ++i, fg += 4) {
              if (i % st || j % st || k % st || i / st >= d.x() || j / st >= d.y()) continue;
              encode(fg, 1, local(i / st, j / st, k / st - c0));
            }
          }
      });
    } else {
      // The samples as stored, and central differences of them.
      const Vec3i d0 = volume.dims;
      const Mat3f M = (volume.direction * volume.spacing.cwiseInverse().asDiagonal()).cast<float>();
#pragma omp parallel for schedule(static) collapse(2)
      for (int k = c0; k < c1; ++k)
        for (int j = 0; j < d.y(); ++j)
          for (int i = 0; i < d.x(); ++i) {
            const auto at = [&](int x, int y, int z) {
              return volume.at(std::clamp(x, 0, d0.x() - 1), std::clamp(y, 0, d0.y() - 1), std::clamp(z, 0, d0.z() - 1));
            };
            const int x = i * st, y = j * st, z = k * st;
            const Vec3f g = M * Vec3f(at(x + 1, y, z) - at(x - 1, y, z), at(x, y + 1, z) - at(x, y - 1, z),
                                      at(x, y, z + 1) - at(x, y, z - 1));
            const float fg[4] = {volume.at(x, y, z), g.x(), g.y(), g.z()};
            encode(fg, 1, local(i, j, k - c0));
          }
    }
    glTextureSubImage3D(volume_, 0, 0, 0, c0, d.x(), d.y(), c1 - c0, GL_RED, GL_UNSIGNED_SHORT, texels.data());
    glTextureSubImage3D(normals_, 0, 0, 0, c0, d.x(), d.y(), c1 - c0, GL_RGBA, GL_UNSIGNED_BYTE, normals.data());
    // The slab's slices into the bounds of the bricks they belong to; in parallel over slabs of
    // bricks, each thread its own bricks (a brick's slices in two slabs are met one slab after
    // the other).
    const int bk0 = std::max(0, (c0 - 1) / kBrick), bk1 = std::min(brickDims_.z() - 1, (c1 - 1) / kBrick);
#pragma omp parallel for schedule(dynamic, 1)
    for (int bk = bk0; bk <= bk1; ++bk)
      for (int k = std::max(c0, bk * kBrick); k <= std::min(c1 - 1, (bk + 1) * kBrick); ++k)
        for (int j = 0; j < d.y(); ++j) {
          const uint16_t* row = &texels[local(0, j, k - c0)];
          const int j0 = std::max(0, (j - 1) / kBrick), j1 = std::min(brickDims_.y() - 1, j / kBrick);
          for (int bi = 0; bi < brickDims_.x(); ++bi) {  // brick bi: voxels bi kBrick .. (bi + 1) kBrick
            uint16_t lo = 65535, hi = 0;
            for (int i = bi * kBrick; i <= std::min(d.x() - 1, (bi + 1) * kBrick); ++i)
              lo = std::min(lo, row[i]), hi = std::max(hi, row[i]);
            for (int bj = j0; bj <= j1; ++bj) {
              const size_t b = (size_t(bk) * brickDims_.y() + bj) * brickDims_.x() + bi;
              brickMin_[b] = std::min(brickMin_[b], lo);
              brickMax_[b] = std::max(brickMax_[b], hi);
            }
          }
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
  const Mat3d indexFromWorld = (grid.direction * grid.spacing.asDiagonal()).inverse();
  const Vec3d invDims = d.cast<double>().cwiseInverse();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = invDims.asDiagonal() * indexFromWorld;
  m.topRightCorner<3, 1>() = -(invDims.asDiagonal() * indexFromWorld * grid.origin) + 0.5 * invDims;
  texFromWorld_ = m.cast<float>();
  minSpacing_ = float(grid.minSpacing());
  refSpacing_ = float(volume.minSpacing());  // opacities are per voxel of the volume, whatever the stride
  glCreateTextures(GL_TEXTURE_1D, 1, &tf_);
  glTextureStorage1D(tf_, 1, GL_RGBA32F, kPreint);
  glCreateTextures(GL_TEXTURE_1D, 1, &preintS_);
  glTextureStorage1D(preintS_, 1, GL_R32F, kPreint);
  glTextureParameteri(preintS_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(preintS_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(preintS_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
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
  glDeleteTextures(1, &preintS_);
  glDeleteTextures(1, &bricks_);
  if (workBuffer_) glDeleteBuffers(1, &workBuffer_);
  glDeleteTextures(1, &macro_);
  glDeleteTextures(1, &normals_);
  glDeleteTextures(1, &ptf_);
}

void VolumePass::setTransferFunction(const TransferFunction& tf) {
  tfAbs_ = tf.resolve(lo_, hi_);
  // Brick occupancy: entry i is the largest opacity within half an entry of its scalar, so a TF
  // peak narrower than the table still marks the bricks around it.
  const double h = (hi_ - lo_) / 255.0;
  tfAlpha_.resize(256);
  for (int i = 0; i < 256; ++i) {
    const double a = std::max(lo_ + h * (i - 0.5), double(lo_)), b = std::min(lo_ + h * (i + 0.5), double(hi_));
    float alpha = std::max(tfAbs_.at(a).w(), tfAbs_.at(b).w());
    for (const TransferFunction::Point& p : tfAbs_.points())
      if (p.scalar >= a && p.scalar <= b) alpha = std::max(alpha, p.rgba.w());
    tfAlpha_[i] = alpha > 0 ? uint8_t(std::max(1L, std::lround(std::min(alpha, 1.0f) * 255))) : 0;
  }
  preintScale_ = -1;  // the pre-integration table is rebuilt at the next draw
  uploadBrickOccupancy();
}

void VolumePass::uploadPreintegration(float opacityScale) {
  // K(s) = integral of the extinction kappa over normalised scalars [0, s], kappa per world unit
  // from the TF opacity per smallest spacing: alpha = 1 - exp(-kappa * spacing). The rgb channels
  // integrate colour x kappa. Sec. "DVR quality" of docs/volumes.md.
  preintScale_ = opacityScale;
  constexpr int kSub = 8;
  std::vector<float> table(4 * kPreint, 0.0f), scalarTable(kPreint, 0.0f);
  Eigen::Vector4d acc = Eigen::Vector4d::Zero();
  double scalarAcc = 0;
  const double ds = 1.0 / (kPreint - 1);
  for (int i = 1; i < kPreint; ++i) {
    for (int q = 0; q < kSub; ++q) {
      const double s = (i - 1 + (q + 0.5) / kSub) * ds;
      const Vec4f c = tfAbs_.at(lo_ + (hi_ - lo_) * s);
      const double alpha = std::clamp(double(c.w()) * opacityScale, 0.0, 0.9999);
      const double kappa = -std::log1p(-alpha) / refSpacing_;
      acc += (ds / kSub) * Eigen::Vector4d(c.x() * kappa, c.y() * kappa, c.z() * kappa, kappa);
      scalarAcc += (ds / kSub) * s * kappa;
    }
    for (int k = 0; k < 4; ++k) table[4 * i + k] = float(acc[k]);
    scalarTable[i] = float(scalarAcc);
  }
  glTextureSubImage1D(tf_, 0, 0, kPreint, GL_RGBA, GL_FLOAT, table.data());
  glTextureSubImage1D(preintS_, 0, 0, kPreint, GL_RED, GL_FLOAT, scalarTable.data());
}

void VolumePass::setParticleVolume(GLuint texture3d, const ParticleVolumeGrid& grid, float splatRadiusVoxels) {
  const bool changed = (texture3d != 0) != (particleTex_ != 0);
  particleTex_ = texture3d;
  particleVoxel_ = grid.voxelSize;
  particleReach_ = (std::max(0.0f, splatRadiusVoxels) + 1.0f) * grid.voxelSize;  // radius and a texel of filtering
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

const GlProgram& VolumePass::program(bool particles, bool shading, bool count) {
  auto& program = programs_[(particles ? 1 : 0) + (shading ? 2 : 0) + (count ? 4 : 0)];
  if (!program)
    program = std::make_unique<GlProgram>(particles ? "volume pass with particles" : "volume pass", kVolumeVertex,
                                          fragmentSource(particles, shading, count, kMacro, kPreint).c_str());
  return *program;
}

void VolumePass::draw(const CameraView& view, const VolumeStyle& style) {
  // The rays stop at the depth of what is drawn already (particles, opaque geometry).
  depth_.copyFromBound(view.width, view.height);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  if (style.opacityScale != preintScale_) uploadPreintegration(style.opacityScale);
  const GlProgram& program = this->program(particleTex_ != 0, style.shading, countWork_);
  program.use();
  if (countWork_) {
    if (!workBuffer_) glCreateBuffers(1, &workBuffer_), glNamedBufferStorage(workBuffer_, 8, nullptr, GL_DYNAMIC_STORAGE_BIT);
    const uint32_t zero[2] = {0, 0};
    glNamedBufferSubData(workBuffer_, 0, sizeof zero, zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, workBuffer_);
  }
  const Mat4f worldFromClip = view.clipFromWorld().inverse();
  program.set("u_worldFromClip", worldFromClip);
  program.set("u_texFromWorld", texFromWorld_);
  program.set("u_viewport", Vec2f(float(view.width), float(view.height)));
  program.set("u_light", view.lightDirWorld);
  program.set("u_step", std::max(0.05f, style.stepVoxels) * minSpacing_);
  program.set("u_refStep", refSpacing_);
  program.set("u_tolerance", std::max(0.0f, style.particleToleranceVoxels) * minSpacing_);
  program.set("u_jitter", style.jitter ? 1.0f : 0.0f);
  program.set("u_ambient", style.ambient);
  program.set("u_diffuse", style.diffuse);
  program.set("u_specular", style.specular);
  program.set("u_shininess", style.shininess);
  program.set("u_volume", 0);
  program.set("u_preint", 1);
  program.set("u_preintS", 8);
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
  program.set("u_particleRefStep", particleVoxel_ > 0 ? particleVoxel_ : refSpacing_);
  program.set("u_particleReach", particleReach_);
  glBindTextureUnit(0, volume_);
  glBindTextureUnit(1, tf_);
  glBindTextureUnit(8, preintS_);
  glBindTextureUnit(2, depth_.texture());
  glBindTextureUnit(3, bricks_);
  glBindTextureUnit(7, macro_);
  glBindTextureUnit(4, normals_);
  glBindTextureUnit(5, particleTex_);
  glBindTextureUnit(6, ptf_);
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  if (countWork_) {
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    uint32_t counts[2] = {0, 0};
    glGetNamedBufferSubData(workBuffer_, 0, sizeof counts, counts);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
    lastWork_ = {counts[0], counts[1]};
  } else {
    lastWork_ = {};
  }
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
}

}  // namespace kinvis
