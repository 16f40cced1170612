#pragma once
// Particle-like volume sequences for the codec tests: sparse soft blobs (Gaussian splats) drifting
// a little each frame through a periodic box, like splatted volume particle textures (Sec. V-B).
#include <algorithm>
#include <cmath>
#include <vector>

#include "kinvis/core/rng.hpp"
#include "kinvis/core/types.hpp"

namespace kinvis::test {

/// frameCount x-fastest R8 volumes of dims voxels holding `particles` blobs of Gaussian radius
/// `sigma` voxels (peak 255, sums clamped) moving `speed` voxels per frame in fixed directions.
inline std::vector<uint8_t> particleFrames(Vec3i dims, int frameCount, int particles,
                                           float sigma = 1.2f, float speed = 0.5f,
                                           uint64_t seed = 7) {
  const size_t n = size_t(dims.prod());
  std::vector<uint8_t> frames(n * size_t(frameCount), 0);
  std::vector<float> sum(n);
  std::vector<Vec3f> start(static_cast<size_t>(particles)), velocity(start.size());
  for (int p = 0; p < particles; ++p) {
    Rng rng(seed, uint64_t(p));
    start[size_t(p)] =
        Vec3f(rng.uniform(), rng.uniform(), rng.uniform()).cwiseProduct(dims.cast<float>());
    const Vec3f d(rng.uniform() - 0.5f, rng.uniform() - 0.5f, rng.uniform() - 0.5f);
    velocity[size_t(p)] = speed * d.normalized();
  }
  const int reach = int(std::ceil(3 * sigma));
  for (int f = 0; f < frameCount; ++f) {
    std::fill(sum.begin(), sum.end(), 0.0f);
    for (int p = 0; p < particles; ++p) {
      const Vec3f c = start[size_t(p)] + float(f) * velocity[size_t(p)];
      const Vec3i ci = c.array().floor().cast<int>();
      for (int dz = -reach; dz <= reach; ++dz)
        for (int dy = -reach; dy <= reach; ++dy)
          for (int dx = -reach; dx <= reach; ++dx) {
            const Vec3i q = ci + Vec3i(dx, dy, dz);
            const float r2 = (q.cast<float>() - c).squaredNorm();
            Vec3i w;
            for (int a = 0; a < 3; ++a) w[a] = ((q[a] % dims[a]) + dims[a]) % dims[a];
            sum[size_t(w.x()) + size_t(dims.x()) * (size_t(w.y()) + size_t(dims.y()) * w.z())] +=
                255.0f * std::exp(-r2 / (2 * sigma * sigma));
          }
    }
    uint8_t* out = frames.data() + size_t(f) * n;
    for (size_t v = 0; v < n; ++v) out[v] = uint8_t(std::min(255.0f, std::round(sum[v])));
  }
  return frames;
}

/// Root mean square difference of two byte arrays of count values, intensity units.
inline double rmse(const uint8_t* a, const uint8_t* b, size_t count) {
  double s = 0;
  for (size_t i = 0; i < count; ++i) s += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  return std::sqrt(s / double(count));
}

}  // namespace kinvis::test
