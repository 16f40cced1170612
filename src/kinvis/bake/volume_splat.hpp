#pragma once
// Volume particle textures (Sec. V-B, Fig. 13): each frame of a volume bake splats the particles
// into an 8-bit voxel grid (volume/particle_grid.hpp) that the ray caster samples as a 3-D texture.
#include <cstdint>

#include "kinvis/particles/particle_set.hpp"
#include "kinvis/volume/particle_grid.hpp"

namespace kinvis {

/// Splats every particle as a soft ball of radius `radiusVoxels` (> 0, voxel units) into `out`
/// (grid.voxelCount() bytes, x fastest; cleared first): the value falls smoothly from 255 at the
/// ball's centre to 0 at its rim as 255 (1 - (d/r)^2)^2, and overlapping balls combine by maximum.
/// Balls are clipped at the grid's edge; particles farther out, or with non-finite positions, are
/// ignored. Deterministic on any number of threads.
void splatParticles(const ParticleSet& particles, const ParticleVolumeGrid& grid, float radiusVoxels,
                    uint8_t* out);

}  // namespace kinvis
