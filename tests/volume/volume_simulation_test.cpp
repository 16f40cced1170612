// The same rules as on meshes, on a volume domain (issue 4): PCD aligns particles with the first
// principal direction of the level set, and all rules together keep particles on their level sets.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/volume_domain.hpp"

namespace kinvis {
namespace {

/// DESIGN.md pcd_alignment: mean |d . c| over particles with anisotropy > 0.2.
double pcdAlignment(const Simulation& sim) {
  const auto& p = sim.particles();
  const auto& f = sim.frames();
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (f.anisotropy[i] > 0.2f) sum += std::fabs(p.direction(i).dot(f.pcd(i))), ++n;
  return n ? sum / double(n) : 0.0;
}

std::shared_ptr<const VolumeDomain> torusDomain() {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:torus-field?n=64"));
  return std::make_shared<VolumeDomain>(v, ParticleTransferFunction::narrow({0.25}, 1e-5));
}

TEST(VolumeSimulation, PcdAlignsWithThePrincipalDirectionOnTheTorusField) {
  SimulationOptions opt;
  opt.particles = 2000;
  opt.seed = 4;
  Simulation sim(torusDomain(), opt);
  sim.setEnabledRules({"pcd"});
  sim.refresh();
  const double before = pcdAlignment(sim);
  EXPECT_LT(before, 0.75);  // random tangent directions: ~2/pi
  for (int s = 0; s < 150; ++s) sim.step();
  sim.refresh();
  EXPECT_GE(pcdAlignment(sim), 0.9);
}

TEST(VolumeSimulation, AllRulesKeepParticlesOnTwoNestedLevelSets) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:orbital?n=48"));
  auto domain = std::make_shared<VolumeDomain>(v, ParticleTransferFunction::narrow({0.2, 0.5}, 1e-5));
  SimulationOptions opt;
  opt.particles = 3000;
  Simulation sim(domain, opt);
  for (int s = 0; s < 100; ++s) sim.step();
  const auto& p = sim.particles();
  double worst = 0;
  size_t inner = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    worst = std::max(worst, domain->surfaceDistance(p, i));
    EXPECT_TRUE(std::isfinite(p.px[i]) && std::isfinite(p.dx[i]));
    EXPECT_TRUE(std::fabs(p.iso[i] - 0.2f) < 1e-4f || std::fabs(p.iso[i] - 0.5f) < 1e-4f);
    inner += p.iso[i] > 0.35f;
  }
  EXPECT_LE(worst, 0.05 * domain->fields().voxel());
  // Both level sets keep particles (density control respawns by the PTF).
  EXPECT_GT(inner, p.size() / 20);
  EXPECT_LT(inner, p.size() * 19 / 20);
}

}  // namespace
}  // namespace kinvis
