// The default particle count and size (docs/particles.md "Default count and size"): at the default
// view the particles of two very different models lie the same few pixels apart, which a fixed
// count does not give; the clamps hold.
#include "kinvis/look/particle_defaults.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/particles/metrics.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/render/default_view.hpp"

namespace kinvis {
namespace {

// Mean nearest-neighbour distance of `count` particles spawned on `domain`, in pixels of `view`.
double nnSpacingPixels(std::shared_ptr<const Domain> domain, size_t count, const CameraView& view) {
  Simulation sim(std::move(domain), SimulationOptions{.particles = count});
  return measure(sim).nnDistanceMean / view.worldPerPixel;
}

TEST(ParticleDefaults, SameOnScreenSpacingForABallAndAThinRing) {
  const ParticleDefaultsOptions options;
  double spacing[2], fixedSpacing[2];
  size_t counts[2];
  int k = 0;
  for (const char* spec : {"builtin:sphere?n=20", "builtin:torus?R=1&r=0.08&n=96"}) {
    auto domain = std::make_shared<SurfaceDomain>(makeBuiltinMesh(parseBuiltinSpec(spec)));
    const CameraView view =
        defaultCamera(domain->bounds(), ViewConvention::YUp, 4.0f / 3).view(1024, 768);
    const ParticleDefaults d = defaultParticles(domain->area(), view.worldPerPixel);
    counts[k] = d.count;
    spacing[k] = nnSpacingPixels(domain, d.count, view);
    fixedSpacing[k] = nnSpacingPixels(domain, 10000, view);
    // Uniform random sites: mean nearest-neighbour distance 0.5 sqrt(area / count).
    EXPECT_GT(spacing[k], 0.4 * options.spacingPixels) << spec;
    EXPECT_LT(spacing[k], 0.65 * options.spacingPixels) << spec;
    EXPECT_NEAR(d.sizePixels, options.sizeFraction * options.spacingPixels, 0.05) << spec;
    ++k;
  }
  EXPECT_GT(counts[0], 2 * counts[1]);  // the ball has far more area in about the same frame
  EXPECT_LT(std::max(spacing[0], spacing[1]) / std::min(spacing[0], spacing[1]), 1.15);
  // What the rule fixes: one fixed count leaves the ring's particles far closer on screen.
  EXPECT_GT(fixedSpacing[0] / fixedSpacing[1], 1.4);
}

TEST(ParticleDefaults, CountScalesWithAreaOverPixelAreaWithinTheClamps) {
  const ParticleDefaultsOptions o;
  const double wpp = 0.01;
  const ParticleDefaults mid = defaultParticles(20000 * std::pow(o.spacingPixels * wpp, 2), wpp);
  EXPECT_EQ(mid.count, 20000u);
  EXPECT_NEAR(mid.spacingPixels, o.spacingPixels, 1e-3);
  // Four times the pixel area (half the image size): a quarter of the particles.
  EXPECT_EQ(defaultParticles(20000 * std::pow(o.spacingPixels * wpp, 2), 2 * wpp).count, 5000u);
  // A tiny model gets the minimum count, packed closer, with the smallest dots; a huge one the
  // maximum, spread wider, with the largest.
  const ParticleDefaults tiny = defaultParticles(1e-6, wpp);
  EXPECT_EQ(tiny.count, o.minCount);
  EXPECT_FLOAT_EQ(tiny.sizePixels, o.minSizePixels);
  const ParticleDefaults few = defaultParticles(250 * std::pow(o.spacingPixels * wpp, 2), wpp);
  EXPECT_EQ(few.count, o.minCount);
  EXPECT_NEAR(few.spacingPixels, 0.5 * o.spacingPixels, 1e-3);  // 1000 where 250 were wanted
  const ParticleDefaults huge = defaultParticles(1e9, wpp);
  EXPECT_EQ(huge.count, o.maxCount);
  EXPECT_FLOAT_EQ(huge.sizePixels, o.maxSizePixels);
  EXPECT_EQ(defaultParticles(std::nan(""), wpp).count, o.minCount);
  EXPECT_EQ(defaultParticles(1.0, 0.0).count, o.minCount);
}

}  // namespace
}  // namespace kinvis
