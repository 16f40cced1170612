#include "kinvis/bake/oriented_texture.hpp"

#include <algorithm>
#include <cmath>
#include <string>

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

// White noise that depends only on (seed, texel): the same on any thread count.
float noiseAt(uint32_t seed, uint32_t texel, float density) {
  uint64_t z = (uint64_t(seed) << 32 | texel) + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return float(z >> 40) * (1.f / 16777216.f) < density ? 1.f : 0.f;
}

float smoothstep(float lo, float hi, float x) {
  if (!(hi > lo)) return x >= hi ? 1.f : 0.f;
  const float t = std::clamp((x - lo) / (hi - lo), 0.f, 1.f);
  return t * t * (3 - 2 * t);
}

}  // namespace

AtlasDirections atlasDirections(const TriMesh& mesh, const SurfaceAtlas& atlas, const AtlasTexels& texels,
                                const VertexCurvature& curvature, int field) {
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
    const Vec3d e1 = mesh.positions[tri[1]].cast<double>() - p0, e2 = mesh.positions[tri[2]].cast<double>() - p0;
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
                                         const VertexCurvature& curvature, const OrientedTextureOptions& options) {
  if (options.field != 1 && options.field != 2)
    throw InputError("oriented texture field", "", std::to_string(options.field) + "; expected 1 or 2");
  if (!(options.strokeLength > 0))
    throw InputError("oriented texture stroke length", "", "expected a positive length in world units");
  if (!(options.noiseDensity > 0 && options.noiseDensity < 1))
    throw InputError("oriented texture noise density", "", "expected a fraction between 0 and 1");
  if (!(options.minAnisotropy >= 0 && options.minAnisotropy < 0.5f))
    throw InputError("oriented texture minimum anisotropy", "", "expected 0 <= value < 0.5");

  const AtlasTexels texels = rasterizeAtlas(mesh, atlas);
  const AtlasDirections dirs = atlasDirections(mesh, atlas, texels, curvature, options.field);
  const int n = atlas.size;
  const float p = options.noiseDensity;
  const int steps = std::max(1, int(std::lround(0.5 * options.strokeLength * atlas.texelsPerWorld)));
  auto chartAt = [&](int32_t t) { return texels.face[t] < 0 ? -1 : atlas.chartOfFace[texels.face[t]]; };

  std::vector<uint8_t> image(size_t(n) * n, 128);
#pragma omp parallel for schedule(static)
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int32_t t = j * n + i, chart = chartAt(t);
      if (chart < 0 || dirs.direction[t].isZero()) continue;
      // Box-kernel LIC: average the noise along the streamline both ways from the texel centre,
      // one-texel steps, stopping at the chart's edge (Cabral and Leedom 1993).
      float sum = noiseAt(options.seed, uint32_t(t), p);
      int count = 1;
      for (float sign : {1.f, -1.f}) {
        Vec2f pos(i + 0.5f, j + 0.5f), d = sign * dirs.direction[t];
        for (int s = 0; s < steps; ++s) {
          pos += d;
          const int qi = int(std::floor(pos.x())), qj = int(std::floor(pos.y()));
          if (qi < 0 || qj < 0 || qi >= n || qj >= n) break;
          const int32_t q = qj * n + qi;
          if (chartAt(q) != chart) break;
          const Vec2f dq = dirs.direction[q];
          if (dq.isZero()) break;
          d = dq.dot(d) < 0 ? Vec2f(-dq) : dq;
          sum += noiseAt(options.seed, uint32_t(q), p);
          ++count;
        }
      }
      // The mean of `count` noise samples has spread sqrt(p (1-p) / count): scale it to a fixed
      // contrast, faded to grey where the principal directions are unreliable.
      const float z = (sum / count - p) / std::sqrt(p * (1 - p) / count);
      const float fade = smoothstep(options.minAnisotropy, 2 * options.minAnisotropy, dirs.anisotropy[t]);
      image[t] = uint8_t(std::lround(std::clamp(0.5f + 0.2f * fade * z, 0.f, 1.f) * 255));
    }
  return image;
}

}  // namespace kinvis
