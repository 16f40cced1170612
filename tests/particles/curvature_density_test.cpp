// Sec. IV-D's curvature factor moves the density: "the calculated density can be artificially
// manipulated based on ... curvature magnitude to further prune particles", so with
// density.curvature on, high |k1| holds fewer particles in the steady state of the whole rule set,
// without a flood of respawns, and respawns go where the weights want them.
#include <gtest/gtest.h>

#include <algorithm>

#include "kinvis/particles/rules/rules.hpp"
#include "sim_fixture.hpp"

namespace kinvis {
namespace {

using test::makeSim;
using test::runFor;

constexpr float kDocumentedStrength = 2;  // docs/particles.md

struct Steady {
  double ratio = 0;  // curvature_density_ratio, averaged over the second half of the run
  uint64_t respawns = 0;
};

Steady ellipsoidRun(const std::vector<std::string>& rules, float strength, int steps, uint64_t seed,
                    SimulationOptions options = {}) {
  auto sim = makeSim("builtin:ellipsoid", 4000, rules, seed, options);
  static_cast<DensityRule*>(sim->rule("density"))->curvature = strength;
  runFor(*sim, steps / 2);
  Steady s;
  const int samples = 16;
  for (int k = 0; k < samples; ++k) s.ratio += runFor(*sim, steps / 2 / samples).curvatureDensityRatio / samples;
  s.respawns = sim->respawnCount();
  return s;
}

// The ratio of the low- to the high-curvature quarter that density ~ 1 / weight would give.
double targetRatio(float strength) {
  auto sim = makeSim("builtin:ellipsoid", 4000, {"density"});
  auto* rule = static_cast<DensityRule*>(sim->rule("density"));
  rule->curvature = strength;
  std::vector<float> k1 = sim->siteCurvatures();
  std::vector<float> sorted = k1;
  std::sort(sorted.begin(), sorted.end());
  const float low = sorted[k1.size() / 4], high = sorted[3 * k1.size() / 4];
  double a = 0, b = 0;
  for (float k : k1) {
    if (k <= low) a += 1 / rule->curvatureWeight(k, sim->typicalCurvature());
    if (k >= high) b += 1 / rule->curvatureWeight(k, sim->typicalCurvature());
  }
  return a / b;
}

TEST(CurvatureDensity, UniformPlacementGivesARatioOfOne) {
  auto sim = makeSim("builtin:ellipsoid", 20000, {"none"});
  const SimulationMetrics m = measure(*sim);
  EXPECT_NEAR(m.curvatureDensityRatio, 1.0, 0.06);
  EXPECT_GT(sim->typicalCurvature(), 1.0f);  // |k1| spans about 0.5 to 5 on the default axes
  EXPECT_LT(sim->typicalCurvature(), 3.0f);
}

TEST(CurvatureDensity, FewerParticlesWhereCurvedWithAllRulesAtTheDocumentedStrength) {
  // Before, the weights only shortened lives in curved regions; the particles were reborn there
  // (respawn by area) and pushed back (even repulsion), so the density hardly moved while the
  // respawns rose (issue 15: 0.81 -> 0.95 of the mean in the most curved quarter, 17 k -> 285 k).
  const std::vector<std::string> all{"pcd", "flock", "repel", "density"};
  Steady off, on;
  for (uint64_t seed : {1, 2}) {
    const Steady a = ellipsoidRun(all, 0, 1200, seed), b = ellipsoidRun(all, kDocumentedStrength, 1200, seed);
    off.ratio += a.ratio / 2, off.respawns += a.respawns;
    on.ratio += b.ratio / 2, on.respawns += b.respawns;
  }
  EXPECT_GE(on.ratio, 1.5 * off.ratio) << "off " << off.ratio << ", on " << on.ratio;
  EXPECT_LE(double(on.respawns), 1.2 * double(off.respawns));  // the issue allows 2x
}

TEST(CurvatureDensity, RespawnsAloneReachTheWeightedTarget) {
  // Particles that barely move: only removal and respawn shape the density, so it follows the
  // weights' target if respawn honours them (by area it would stay at 1).
  SimulationOptions still;
  still.speed = 1e-7f;
  still.lifetime = 100;
  auto sim = makeSim("builtin:ellipsoid", 4000, {"density"}, 1, still);
  static_cast<DensityRule*>(sim->rule("density"))->curvature = kDocumentedStrength;
  const SimulationMetrics m = runFor(*sim, 600);
  const double target = targetRatio(kDocumentedStrength);
  EXPECT_GT(target, 3.0);
  EXPECT_NEAR(m.curvatureDensityRatio, target, 0.2 * target);  // by area it would stay near 1
}

TEST(CurvatureDensity, RepulsionAloneHoldsTheWeightedTarget) {
  // Charged repulsion (charge ~ weight, radius ~ sqrt(weight)) holds density ~ 1 / weight; with
  // even charges it would spread the particles evenly again.
  const Steady s = ellipsoidRun({"repel", "density"}, kDocumentedStrength, 1200, 1);
  EXPECT_GT(s.ratio, 0.8 * targetRatio(kDocumentedStrength));
}

}  // namespace
}  // namespace kinvis
