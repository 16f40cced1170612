#pragma once
// Particle textures from a looped sequence (Sec. V): surface discs splatted into the atlas, one
// texture per frame and density level (V-A), and soft balls splatted into a voxel grid per frame
// for volumes (V-B).
#include <cstdint>
#include <vector>

#include "kinvis/bake/bake_files.hpp"
#include "kinvis/bake/loop.hpp"
#include "kinvis/bake/surface_splat.hpp"
#include "kinvis/bake/volume_splat.hpp"

namespace kinvis {

/// Splats every frame of `loop` at every density level: level l holds the particles whose
/// levelRank is below levelDensity(l), as discs of world radius `radius`; gutters are dilated.
/// Frames are baked in parallel. Coverage of level l+1 never exceeds that of level l.
TextureLayers bakeSurfaceTextures(const LoopedSequence& loop, const SurfaceSplatter& splatter,
                                  int atlasSize, int levels, float radius);

/// Splats every frame of `loop` into `grid` as balls of `radiusVoxels`: loop.frames volumes of
/// grid.dims voxels, one after the other, x fastest.
std::vector<uint8_t> bakeVolumeFrames(const LoopedSequence& loop, const ParticleVolumeGrid& grid,
                                      float radiusVoxels);

}  // namespace kinvis
