#include "kinvis/bake/texture_bake.hpp"

#include <algorithm>
#include <cmath>

namespace kinvis {

TextureLayers bakeSurfaceTextures(const LoopedSequence& loop, const SurfaceSplatter& splatter,
                                  int atlasSize, int levels, float radius) {
  TextureLayers layers;
  layers.size = atlasSize;
  layers.frames = loop.frames;
  layers.levels = levels;
  const size_t texels = size_t(atlasSize) * size_t(atlasSize);
  layers.texels.assign(texels * size_t(levels) * size_t(loop.frames), 0);
  const int jobs = levels * loop.frames;
#pragma omp parallel
  {
    std::vector<float> coverage(texels);
#pragma omp for schedule(dynamic)
    for (int job = 0; job < jobs; ++job) {
      const int level = job / loop.frames, frame = job % loop.frames;
      std::fill(coverage.begin(), coverage.end(), 0.0f);
      const float keep = levelDensity(level);
      const LoopSample* samples = loop.frame(frame);
      for (size_t i = 0; i < loop.frameSize(frame); ++i) {
        const LoopSample& s = samples[i];
        if (s.face >= 0 && levelRank(s.id) < keep) splatter.splat(s.face, s.u, s.v, radius, coverage.data());
      }
      splatter.dilate(coverage.data());
      uint8_t* out = layers.data(layers.layer(level, frame));
      for (size_t t = 0; t < texels; ++t) out[t] = uint8_t(std::lround(std::clamp(coverage[t], 0.0f, 1.0f) * 255.0f));
    }
  }
  return layers;
}

std::vector<uint8_t> bakeVolumeFrames(const LoopedSequence& loop, const ParticleVolumeGrid& grid,
                                      float radiusVoxels) {
  const size_t voxels = size_t(grid.dims.x()) * size_t(grid.dims.y()) * size_t(grid.dims.z());
  std::vector<uint8_t> frames(voxels * size_t(loop.frames), 0);
#pragma omp parallel for schedule(dynamic)
  for (int f = 0; f < loop.frames; ++f) {
    ParticleSet particles;
    particles.resize(loop.frameSize(f));
    const LoopSample* samples = loop.frame(f);
    for (size_t i = 0; i < particles.size(); ++i) {
      particles.px[i] = samples[i].x, particles.py[i] = samples[i].y, particles.pz[i] = samples[i].z;
      particles.id[i] = samples[i].id;
      particles.iso[i] = samples[i].iso;
    }
    splatParticles(particles, grid, radiusVoxels, frames.data() + size_t(f) * voxels);
  }
  return frames;
}

}  // namespace kinvis
