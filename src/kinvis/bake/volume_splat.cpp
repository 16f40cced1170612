#include "kinvis/bake/volume_splat.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "kinvis/core/error.hpp"

namespace kinvis {

void splatParticles(const ParticleSet& particles, const ParticleVolumeGrid& grid, float radiusVoxels,
                    uint8_t* out) {
  KINVIS_CHECK(radiusVoxels > 0 && std::isfinite(radiusVoxels), "the splat radius must be > 0 voxels");
  const Vec3i d = grid.dims;
  std::memset(out, 0, grid.voxelCount());
  const float r = radiusVoxels, r2 = r * r;
  const int reach = int(std::ceil(r));
  // Bucket particles by the slice nearest their centre (extended by `reach` on both sides), so
  // each slice is written by one thread from the particles that can touch it: no races, and the
  // max-combine makes the result independent of the order.
  const int nb = d.z() + 2 * reach;
  std::vector<uint32_t> start(size_t(nb) + 1, 0), order;
  std::vector<int> bucket(particles.size(), -1);
  for (size_t i = 0; i < particles.size(); ++i) {
    const Vec3f g = grid.gridFromWorld(particles.position(i));
    if (!g.allFinite()) continue;
    bool near = true;
    for (int a = 0; a < 3; ++a) near = near && g[a] > -0.5f - r && g[a] < float(d[a]) - 0.5f + r;
    if (!near) continue;
    const int b = std::clamp(int(std::lround(g.z())) + reach, 0, nb - 1);
    bucket[i] = b;
    ++start[size_t(b) + 1];
  }
  for (int b = 0; b < nb; ++b) start[size_t(b) + 1] += start[size_t(b)];
  order.resize(start.back());
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < particles.size(); ++i)
      if (bucket[i] >= 0) order[fill[size_t(bucket[i])]++] = uint32_t(i);
  }
#pragma omp parallel for schedule(dynamic, 1)
  for (int k = 0; k < d.z(); ++k) {
    uint8_t* slice = out + size_t(k) * size_t(d.x()) * size_t(d.y());
    // A particle whose nearest slice is c touches k only when |k - c| <= reach.
    for (int b = k; b <= k + 2 * reach; ++b)
      for (uint32_t s = start[size_t(b)]; s < start[size_t(b) + 1]; ++s) {
        const Vec3f g = grid.gridFromWorld(particles.position(order[s]));
        const float dz2 = (float(k) - g.z()) * (float(k) - g.z());
        if (dz2 >= r2) continue;
        const float rxy = std::sqrt(r2 - dz2);
        const int j0 = std::max(0, int(std::ceil(g.y() - rxy))), j1 = std::min(d.y() - 1, int(std::floor(g.y() + rxy)));
        const int i0 = std::max(0, int(std::ceil(g.x() - rxy))), i1 = std::min(d.x() - 1, int(std::floor(g.x() + rxy)));
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) {
            const float dx = float(i) - g.x(), dy = float(j) - g.y();
            const float q = (dx * dx + dy * dy + dz2) / r2;
            if (q >= 1) continue;
            const float w = (1 - q) * (1 - q);
            uint8_t& v = slice[size_t(j) * size_t(d.x()) + size_t(i)];
            v = std::max(v, uint8_t(std::lround(255 * w)));
          }
      }
  }
}

}  // namespace kinvis
