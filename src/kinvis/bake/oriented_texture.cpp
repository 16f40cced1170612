#include "kinvis/bake/oriented_texture.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinvis/bake/surface_splat.hpp"
#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {

// Least-squares (a, b) with a e1 + b e2 = d for d in (or near) the plane of e1, e2.
Vec2d planeCoords(const Vec3d& e1, const Vec3d& e2, const Vec3d& d) {
  const double g11 = e1.dot(e1), g12 = e1.dot(e2), g22 = e2.dot(e2);
  const double det = g11 * g22 - g12 * g12;
  if (!(std::abs(det) > 0)) return Vec2d::Zero();
  const double r1 = e1.dot(d), r2 = e2.dot(d);
  return Vec2d((g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det);
}

// Uniform [0, 1) that depends only on (seed, index): the same on any thread count.
float noiseUniform(uint32_t seed, uint32_t index) {
  uint64_t z = (uint64_t(seed) << 32 | index) + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return float(z >> 40) * (1.f / 16777216.f);
}

// White noise texel: 1 with probability `density`.
float noiseAt(uint32_t seed, uint32_t texel, float density) {
  return noiseUniform(seed, texel) < density ? 1.f : 0.f;
}

float smoothstep(float lo, float hi, float x) {
  if (!(hi > lo)) return x >= hi ? 1.f : 0.f;
  const float t = std::clamp((x - lo) / (hi - lo), 0.f, 1.f);
  return t * t * (3 - 2 * t);
}

// What both styles need: the rasterized atlas, the field in texel space, and each texel's chart.
struct TextureInput {
  const SurfaceAtlas& atlas;
  AtlasTexels texels;
  AtlasDirections dirs;
  std::vector<int32_t> chart;  // per texel, -1 = none
};

// Contrast where the field is reliable, 0 where it is not (|k1| ~ |k2|: umbilic or flat).
float fadeAt(const TextureInput& in, const OrientedTextureOptions& o, int32_t t) {
  return smoothstep(o.minAnisotropy, 2 * o.minAnisotropy, in.dirs.anisotropy[t]);
}

// Follows the field from `start` (texel coordinates) for `steps` one-texel steps in direction
// sign * field, staying in `chart`; appends the points reached.
void trace(const TextureInput& in, int32_t chart, Vec2f pos, Vec2f d, int steps,
           std::vector<Vec2f>& out) {
  const int n = in.atlas.size;
  for (int s = 0; s < steps; ++s) {
    const Vec2f next = pos + d;
    const int qi = int(std::floor(next.x())), qj = int(std::floor(next.y()));
    if (qi < 0 || qj < 0 || qi >= n || qj >= n) return;
    const int32_t q = qj * n + qi;
    if (in.chart[q] != chart) return;
    const Vec2f dq = in.dirs.direction[q];
    if (dq.isZero()) return;
    d = dq.dot(d) < 0 ? Vec2f(-dq) : dq;
    pos = next;
    out.push_back(pos);
  }
}

void licImage(const TextureInput& in, const OrientedTextureOptions& o,
              std::vector<uint8_t>& image) {
  const int n = in.atlas.size;
  const float p = o.density;
  const int steps = std::max(1, int(std::lround(0.5 * o.strokeLength * in.atlas.texelsPerWorld)));
  std::vector<Vec2f> line;
#pragma omp parallel for schedule(static) firstprivate(line)
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int32_t t = j * n + i, chart = in.chart[t];
      if (chart < 0 || in.dirs.direction[t].isZero()) continue;
      // Box-kernel LIC: average the noise along the streamline both ways from the texel centre,
      // one-texel steps, stopping at the chart's edge (Cabral and Leedom 1993).
      float sum = noiseAt(o.seed, uint32_t(t), p);
      int count = 1;
      for (float sign : {1.f, -1.f}) {
        line.clear();
        trace(in, chart, Vec2f(i + 0.5f, j + 0.5f), sign * in.dirs.direction[t], steps, line);
        for (const Vec2f& q : line)
          sum += noiseAt(o.seed, uint32_t(int(q.y()) * n + int(q.x())), p);
        count += int(line.size());
      }
      // The mean of `count` noise samples has spread sqrt(p (1-p) / count): scale it to a fixed
      // contrast, faded to grey where the principal directions are unreliable.
      const float z = (sum / count - p) / std::sqrt(p * (1 - p) / count);
      image[t] =
          uint8_t(std::lround(std::clamp(0.5f + 0.2f * fadeAt(in, o, t) * z, 0.f, 1.f) * 255));
    }
}

// Anti-aliased capsule of radius r around segment a-b into `cover` (max), texels of `chart` only.
void drawSegment(const TextureInput& in, int32_t chart, const Vec2f& a, const Vec2f& b, float r,
                 std::vector<float>& cover) {
  const int n = in.atlas.size;
  const int i0 = std::max(0, int(std::floor(std::min(a.x(), b.x()) - r - 1)));
  const int j0 = std::max(0, int(std::floor(std::min(a.y(), b.y()) - r - 1)));
  const int i1 = std::min(n - 1, int(std::ceil(std::max(a.x(), b.x()) + r + 1)));
  const int j1 = std::min(n - 1, int(std::ceil(std::max(a.y(), b.y()) + r + 1)));
  const Vec2f ab = b - a;
  const float len2 = ab.squaredNorm();
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const int32_t t = j * n + i;
      if (in.chart[t] != chart) continue;
      const Vec2f c(i + 0.5f, j + 0.5f);
      const float h = len2 > 0 ? std::clamp((c - a).dot(ab) / len2, 0.f, 1.f) : 0.f;
      const float coverage =
          std::clamp(r + 0.5f - (c - a - h * ab).norm(), 0.f, 1.f);  // one-texel ramp
      cover[t] = std::max(cover[t], coverage);
    }
}

void hatchImage(const TextureInput& in, const OrientedTextureOptions& o,
                std::vector<uint8_t>& image) {
  const int n = in.atlas.size;
  const float tpw = float(in.atlas.texelsPerWorld);
  const float length = std::max(2.f, o.strokeLength * tpw),
              width = std::max(1.f, o.strokeWidth * tpw);
  // Seeds on a jittered grid whose cell holds one stroke: length * width / spacing^2 = density.
  const float spacing = std::sqrt(length * width / o.density);
  const int cells = int(std::ceil(n / spacing));
  const int half = std::max(1, int(std::lround(0.5f * length)));
  std::vector<float> cover(size_t(n) * n, 0.f);
  std::vector<Vec2f> forward, backward;
  for (int cj = 0; cj < cells; ++cj)
    for (int ci = 0; ci < cells; ++ci) {
      const uint32_t cell = uint32_t(cj * cells + ci);
      const Vec2f seed((ci + noiseUniform(o.seed, 2 * cell)) * spacing,
                       (cj + noiseUniform(o.seed, 2 * cell + 1)) * spacing);
      const int si = int(seed.x()), sj = int(seed.y());
      if (si >= n || sj >= n) continue;
      const int32_t t = sj * n + si, chart = in.chart[t];
      if (chart < 0 || in.dirs.direction[t].isZero() || fadeAt(in, o, t) <= 0) continue;
      forward.assign(1, seed), backward.clear();
      trace(in, chart, seed, in.dirs.direction[t], half, forward);
      trace(in, chart, seed, -in.dirs.direction[t], half, backward);
      std::reverse(backward.begin(), backward.end());
      backward.insert(backward.end(), forward.begin(), forward.end());
      for (size_t k = 0; k + 1 < backward.size(); ++k)
        drawSegment(in, chart, backward[k], backward[k + 1], 0.5f * width, cover);
    }
    // Dark strokes on a slightly light ground, so the mean stays near grey; faded like LIC.
#pragma omp parallel for schedule(static)
  for (int64_t t = 0; t < int64_t(cover.size()); ++t) {
    if (in.chart[t] < 0 || in.dirs.direction[t].isZero()) continue;
    const float v = 0.5f + fadeAt(in, o, int32_t(t)) * (0.15f - 0.45f * cover[t]);
    image[t] = uint8_t(std::lround(std::clamp(v, 0.f, 1.f) * 255));
  }
}

}  // namespace

AtlasDirections atlasDirections(const TriMesh& mesh, const SurfaceAtlas& atlas,
                                const AtlasTexels& texels, const VertexCurvature& curvature,
                                int field) {
  KINVIS_CHECK(curvature.size() == mesh.vertexCount(), "curvature of another mesh");
  const std::vector<Vec3d>& dir = field == 2 ? curvature.d2 : curvature.d1;
  AtlasDirections out;
  out.direction.assign(texels.face.size(), Vec2f::Zero());
  out.anisotropy.assign(texels.face.size(), 0.f);
  auto anisotropy = [&](int32_t v) {
    const double a = std::abs(curvature.k1[v]), b = std::abs(curvature.k2[v]);
    return a + b > 0 ? (a - b) / (a + b) : 0.0;
  };
#pragma omp parallel for schedule(static)
  for (int64_t t = 0; t < int64_t(texels.face.size()); ++t) {
    const int32_t f = texels.face[t];
    if (f < 0) continue;
    const auto& tri = mesh.triangles[f];
    const Vec3d p0 = mesh.positions[tri[0]].cast<double>();
    const Vec3d e1 = mesh.positions[tri[1]].cast<double>() - p0,
                e2 = mesh.positions[tri[2]].cast<double>() - p0;
    const Vec2d w = planeCoords(e1, e2, texels.point[t].cast<double>() - p0);
    const double bary[3] = {1 - w.x() - w.y(), w.x(), w.y()};
    // A line field: align each corner's direction with the first corner's before blending.
    Vec3d d = Vec3d::Zero();
    double aniso = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3d dk = dir[tri[k]];
      d += bary[k] * (dk.dot(dir[tri[0]]) < 0 ? Vec3d(-dk) : dk);
      aniso += bary[k] * anisotropy(tri[k]);
    }
    const Vec2d ab = planeCoords(e1, e2, d);
    const Vec2f t1 = atlas.uv[f][1] - atlas.uv[f][0], t2 = atlas.uv[f][2] - atlas.uv[f][0];
    const Vec2f d2 = float(ab.x()) * t1 + float(ab.y()) * t2;
    out.direction[t] = d2.norm() > 0 ? Vec2f(d2.normalized()) : Vec2f::Zero();
    out.anisotropy[t] = float(std::clamp(aniso, 0.0, 1.0));
  }
  return out;
}

std::vector<uint8_t> makeOrientedTexture(const TriMesh& mesh, const SurfaceAtlas& atlas,
                                         const VertexCurvature& curvature,
                                         const OrientedTextureOptions& options) {
  if (options.field != 1 && options.field != 2)
    throw InputError("oriented texture field", "",
                     std::to_string(options.field) + "; expected 1 or 2");
  if (!(options.strokeLength > 0))
    throw InputError("oriented texture stroke length", "",
                     "expected a positive length in world units");
  if (!(options.density > 0 && options.density < 1))
    throw InputError("oriented texture density", "", "expected a fraction between 0 and 1");
  if (!(options.strokeWidth > 0))
    throw InputError("oriented texture stroke width", "",
                     "expected a positive width in world units");
  if (!(options.minAnisotropy >= 0 && options.minAnisotropy < 0.5f))
    throw InputError("oriented texture minimum anisotropy", "", "expected 0 <= value < 0.5");

  TextureInput in{atlas, rasterizeAtlas(mesh, atlas), {}, {}};
  in.dirs = atlasDirections(mesh, atlas, in.texels, curvature, options.field);
  in.chart.resize(in.texels.face.size());
  for (size_t t = 0; t < in.chart.size(); ++t)
    in.chart[t] = in.texels.face[t] < 0 ? -1 : atlas.chartOfFace[in.texels.face[t]];
  std::vector<uint8_t> image(size_t(atlas.size) * atlas.size, 128);
  if (options.style == OrientedTextureStyle::Hatch) {
    hatchImage(in, options, image);
  } else {
    licImage(in, options, image);
  }
  for (const auto& [to, from] : gutterSources(in.texels.face, atlas.size, atlas.gutter))
    image[to] = image[from];
  return image;
}

}  // namespace kinvis
