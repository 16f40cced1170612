// Surface particle textures from a loop (Sec. V-A): each density level is a subset of the one
// before, texel by texel, with about half its coverage; volume frames light the particles' voxels.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "kinvis/bake/texture_bake.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/surface_domain.hpp"

namespace kinvis {
namespace {

TEST(TextureBake, DensityLevelsNestTexelByTexel) {
  auto domain = std::make_shared<SurfaceDomain>(makeBuiltinMesh(parseBuiltinSpec("builtin:sphere?n=16")));
  LoopOptions loopOptions;
  loopOptions.frames = 8;
  loopOptions.warmupSteps = 20;
  SimulationOptions options;
  options.particles = 2000;
  options.lifetime = maxLoopLifetime(loopOptions);
  Simulation sim(domain, options);
  const LoopedSequence loop = recordLoop(sim, loopOptions);
  AtlasOptions atlasOptions;
  atlasOptions.size = 256;
  const SurfaceAtlas atlas = buildAtlas(domain->mesh(), domain->topology(), atlasOptions);
  const SurfaceSplatter splatter(domain->mesh(), domain->topology(), atlas);
  const TextureLayers layers = bakeSurfaceTextures(loop, splatter, 256, 3, 0.5f * sim.spacing());
  ASSERT_EQ(layers.texels.size(), size_t(256 * 256 * 8 * 3));
  const size_t n = 256 * 256;
  for (int f = 0; f < loop.frames; ++f) {
    double sum[3] = {0, 0, 0};
    for (int l = 0; l < 3; ++l) {
      const uint8_t* t = layers.data(layers.layer(l, f));
      for (size_t i = 0; i < n; ++i) sum[l] += t[i];
      if (l == 0) continue;
      const uint8_t* above = layers.data(layers.layer(l - 1, f));
      size_t brighter = 0;
      for (size_t i = 0; i < n; ++i) brighter += t[i] > above[i] ? 1 : 0;
      EXPECT_EQ(brighter, 0u) << "frame " << f << " level " << l;
    }
    EXPECT_NEAR(sum[1] / sum[0], 0.5, 0.12) << "frame " << f;
    EXPECT_NEAR(sum[2] / sum[1], 0.5, 0.15) << "frame " << f;
  }
}

TEST(TextureBake, VolumeFramesLightEveryParticle) {
  const ScalarVolume volume = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=24"));
  LoopedSequence loop;
  loop.frames = 2;
  loop.frameStart = {0, 2, 3};
  const Box3 box = volume.bounds();
  const Vec3f a = box.center(), b = 0.5f * (box.center() + box.hi);
  loop.samples = {{a.x(), a.y(), a.z(), 1, 0, 0, 0, 0, 1, -1, 0, 0, 0.1f, 1, 0},
                  {b.x(), b.y(), b.z(), 1, 0, 0, 0, 0, 1, -1, 0, 0, 0.5f, 2, 0},
                  {b.x(), b.y(), b.z(), 1, 0, 0, 0, 0, 1, -1, 0, 0, 0.5f, 2, 1}};
  const ParticleVolumeGrid grid = particleGridFor(volume, 32);
  const std::vector<uint8_t> frames = bakeVolumeFrames(loop, grid, 1.5f);
  ASSERT_EQ(frames.size(), 2 * grid.voxelCount());
  auto value = [&](int f, const Vec3f& p) {  // brightest of the voxels around p
    const Vec3f g = grid.gridFromWorld(p);
    int best = 0;
    for (int dz = 0; dz <= 1; ++dz)
      for (int dy = 0; dy <= 1; ++dy)
        for (int dx = 0; dx <= 1; ++dx) {
          const size_t i = grid.linear(int(g.x()) + dx, int(g.y()) + dy, int(g.z()) + dz);
          best = std::max(best, int(frames[size_t(f) * grid.voxelCount() + i]));
        }
    return best;
  };
  // No voxel centre is farther than sqrt(3)/2 voxel from a particle: 255 (1 - 0.75 / 1.5^2)^2 = 113.
  EXPECT_GE(value(0, a), 112);
  EXPECT_GE(value(0, b), 112);
  EXPECT_EQ(value(1, a), 0);  // frame 1 holds only the second particle
  EXPECT_GE(value(1, b), 112);
}

}  // namespace
}  // namespace kinvis
