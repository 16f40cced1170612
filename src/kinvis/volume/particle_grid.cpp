#include "kinvis/volume/particle_grid.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/core/error.hpp"

namespace kinvis {

Box3 ParticleVolumeGrid::textureBox() const {
  Box3 box;
  box.extend(worldFromGrid(Vec3f::Constant(-0.5f)));
  box.extend(worldFromGrid(dims.cast<float>() - Vec3f::Constant(0.5f)));
  return box;
}

ParticleVolumeGrid particleGridFor(const ScalarVolume& volume, int maxDim) {
  KINVIS_CHECK(maxDim >= 1, "a particle grid needs at least one voxel per axis");
  const Box3 box = volume.bounds();
  KINVIS_CHECK(!box.empty(), "the volume has no samples");
  const Vec3f extent = box.hi - box.lo;
  ParticleVolumeGrid grid;
  grid.voxelSize = std::max(extent.maxCoeff(), 1e-30f) / float(maxDim);
  for (int a = 0; a < 3; ++a) {
    // The small slack keeps an exact multiple of the voxel from gaining a voxel to rounding.
    grid.dims[a] = std::clamp(int(std::ceil(extent[a] / grid.voxelSize - 1e-4f)), 1, maxDim);
    grid.origin[a] = box.center()[a] - 0.5f * float(grid.dims[a] - 1) * grid.voxelSize;
  }
  return grid;
}

}  // namespace kinvis
