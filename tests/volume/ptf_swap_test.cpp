// A live PTF edit (Sec. IV-D, Fig. 9): VolumeDomain::withPtf shares the derived fields, and
// Simulation::setDomain keeps the particles the new PTF admits and respawns the others at once,
// all of them staying on their own level sets. On sphere-field f(p) = |p| the level set of
// isovalue v is the sphere of radius v, so "on its level set" is checked analytically too.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/volume_domain.hpp"

namespace kinvis {
namespace {

std::shared_ptr<const VolumeDomain> sphereFieldDomain(ParticleTransferFunction ptf) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=48"));
  return std::make_shared<VolumeDomain>(v, std::move(ptf));
}

/// A trapezoid PTF: 0 at lo, 1 on [lo + 0.05, hi - 0.05], 0 at hi.
ParticleTransferFunction band(double lo, double hi) {
  return ParticleTransferFunction({lo, lo + 0.05, hi - 0.05, hi}, {0, 1, 1, 0});
}

SimulationOptions options() {
  SimulationOptions o;
  o.particles = 3000;
  o.seed = 11;
  return o;
}

/// Largest | |p| - iso | over the particles: the distance from the own sphere, world units.
double maxSphereError(const ParticleSet& p) {
  double worst = 0;
  for (size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, std::fabs(double(p.position(i).norm()) - double(p.iso[i])));
  return worst;
}

TEST(PtfSwap, WithPtfSharesTheFieldsInsteadOfRecomputingThem) {
  const auto base = sphereFieldDomain(band(0.3, 0.6));
  const auto next = base->withPtf(band(0.45, 0.75));
  EXPECT_EQ(next->sharedFields().get(), base->sharedFields().get()) << "the same fields object";
  EXPECT_EQ(base->sharedFields().use_count(), 2);
  EXPECT_EQ(next->ptf().scalars(), band(0.45, 0.75).scalars());
  EXPECT_GT(next->spawnCellCount(), 0u);
  // Sphere areas 4 pi r^2 weighted by the trapezoids: the outer band has the larger area.
  EXPECT_GT(next->area(), 1.5 * base->area());
  EXPECT_THROW(base->withPtf(band(2.5, 3.0)), InputError) << "no level set of the volume";
}

TEST(PtfSwap, AdmittedParticlesStayAndTheOthersAreRespawnedOnTheNewBand) {
  const auto base = sphereFieldDomain(band(0.3, 0.6));
  Simulation sim(base, options());
  for (int s = 0; s < 5; ++s) sim.step();
  const auto next = base->withPtf(band(0.45, 0.75));

  std::map<uint32_t, float> kept;  // id -> isovalue of the particles the new PTF admits
  for (size_t i = 0; i < sim.particles().size(); ++i)
    if (next->ptf().at(sim.particles().iso[i]) > 0)
      kept[sim.particles().id[i]] = sim.particles().iso[i];
  const size_t n = sim.particles().size();
  ASSERT_GT(kept.size(), n / 10) << "the bands overlap on [0.45, 0.6]";
  ASSERT_LT(kept.size(), n - n / 10);

  const size_t respawned = sim.setDomain(next);
  EXPECT_EQ(respawned, n - kept.size());
  EXPECT_EQ(sim.sharedDomain().get(), next.get());
  EXPECT_EQ(sim.particles().size(), n) << "the budget stays";
  size_t found = 0;
  for (size_t i = 0; i < n; ++i) {
    const auto it = kept.find(sim.particles().id[i]);
    if (it == kept.end()) continue;
    ++found;
    EXPECT_EQ(sim.particles().iso[i], it->second) << "a kept particle stays on its level set";
  }
  EXPECT_EQ(found, kept.size());

  for (int s = 0; s < 30; ++s) sim.step();
  const float voxel = next->fields().voxel();
  double worstDistance = 0;
  for (size_t i = 0; i < n; ++i) {
    ASSERT_GT(next->ptf().at(sim.particles().iso[i]), 0.0) << "isovalue " << sim.particles().iso[i];
    worstDistance = std::max(worstDistance, next->surfaceDistance(sim.particles(), i));
  }
  EXPECT_LE(worstDistance, 0.05 * voxel);
  EXPECT_LE(maxSphereError(sim.particles()), 0.5 * voxel) << "on the sphere |p| = iso";
}

TEST(PtfSwap, MovingANarrowPeakMovesEveryParticleToTheNewSphere) {
  const auto base = sphereFieldDomain(ParticleTransferFunction::narrow({0.4}, 1e-4));
  Simulation sim(base, options());
  for (int s = 0; s < 3; ++s) sim.step();
  const float spacingBefore = sim.spacing();
  const size_t n = sim.particles().size();
  EXPECT_EQ(sim.setDomain(base->withPtf(ParticleTransferFunction::narrow({0.7}, 1e-4))), n);
  // Area grows by (0.7 / 0.4)^2, so the mean spacing grows by 0.7 / 0.4.
  EXPECT_NEAR(sim.spacing() / spacingBefore, 0.7 / 0.4, 0.05);
  for (int s = 0; s < 10; ++s) sim.step();
  double meanRadius = 0;
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(sim.particles().iso[i], 0.7, 2e-4);
    meanRadius += sim.particles().position(i).norm();
  }
  EXPECT_NEAR(meanRadius / double(n), 0.7, 0.01);
  EXPECT_LE(maxSphereError(sim.particles()), 0.5 * sim.domain().bounds().diagonal() / 48);
}

}  // namespace
}  // namespace kinvis
