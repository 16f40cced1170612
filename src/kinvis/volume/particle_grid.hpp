#pragma once
// The voxel grid that volume particle textures (Sec. V-B, Fig. 13) are splatted into and that the
// ray caster samples as a 3-D texture. The grid is axis-aligned in the world frame with isotropic
// voxels, so a volume with anisotropic spacing (or direction cosines) gets a particle grid whose
// balls are round in world units.
//   world = origin + voxelSize * ijk     (ijk in voxel units, voxel centres at integers)
// Geometry only: the bake writes such grids and the renderer draws them, neither knowing the other.
#include <cstddef>

#include "kinvis/core/types.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// The voxel grid particle frames are splatted into.
struct ParticleVolumeGrid {
  Vec3i dims{1, 1, 1};        ///< voxels per axis
  Vec3f origin{0, 0, 0};      ///< world position of voxel (0, 0, 0)'s centre
  float voxelSize = 1;        ///< world units per voxel (isotropic)

  /// World position of a (fractional) voxel index.
  Vec3f worldFromGrid(const Vec3f& ijk) const { return origin + voxelSize * ijk; }
  /// Fractional voxel index of a world position (inverse of worldFromGrid).
  Vec3f gridFromWorld(const Vec3f& world) const { return (world - origin) / voxelSize; }
  /// Number of voxels (bytes of one splatted frame).
  size_t voxelCount() const { return size_t(dims.x()) * size_t(dims.y()) * size_t(dims.z()); }
  /// Linear index of voxel (i, j, k), x fastest (no bounds check).
  size_t linear(int i, int j, int k) const {
    return (size_t(k) * size_t(dims.y()) + size_t(j)) * size_t(dims.x()) + size_t(i);
  }
  /// World box covered by the voxels' cells (half a voxel beyond the outer centres): the box a
  /// linearly filtered 3-D texture of this grid spans.
  Box3 textureBox() const;
};

/// A grid whose texture box covers the volume's world box (ScalarVolume::bounds) and is centred on
/// it; the longest side gets maxDim voxels (maxDim >= 1), the others as many as their length needs,
/// with isotropic voxels, so anisotropic spacing is honoured.
ParticleVolumeGrid particleGridFor(const ScalarVolume& volume, int maxDim);

}  // namespace kinvis
