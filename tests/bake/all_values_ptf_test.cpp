// The all-values particle TF of volume bakes (Sec. V-B: particles "simulated for the entire volume
// (all scalar values)"): on sphere-field (f = distance to the centre, |grad f| = 1) the coarea
// formula says the share of particles on isovalues below s equals the share of the volume where
// f < s; simulated particles stay on the level set they were born on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/volume_domain.hpp"

namespace kinvis {
namespace {

/// Share of the cube [-1, 1]^3 where |x| < s (midpoint rule on 100^3 points).
double volumeShareBelow(double s) {
  size_t below = 0;
  const int n = 100;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3d p = (Vec3d(i, j, k) + Vec3d::Constant(0.5)) * (2.0 / n) - Vec3d::Ones();
        below += p.norm() < s ? 1 : 0;
      }
  return double(below) / (double(n) * n * n);
}

TEST(AllValuesPtf, CoversTheVolumesWholeValueRange) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=24"));
  const ParticleTransferFunction ptf = ParticleTransferFunction::everywhere(v);
  const auto [lo, hi] = v.valueRange();
  EXPECT_EQ(ptf.bands().size(), 1u);
  EXPECT_DOUBLE_EQ(ptf.support().first, lo);
  EXPECT_DOUBLE_EQ(ptf.support().second, hi);
  for (double s : {double(lo), 0.5 * (lo + hi), double(hi)}) EXPECT_DOUBLE_EQ(ptf.at(s), 1.0);
  EXPECT_EQ(ptf.at(hi + 1e-3), 0.0);
  ScalarVolume flat = v;
  std::fill(flat.values.begin(), flat.values.end(), 0.5f);
  EXPECT_THROW(ParticleTransferFunction::everywhere(flat), InputError);
}

TEST(AllValuesPtf, SpreadsParticlesOverLevelSetsInProportionToTheirArea) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=48"));
  const VolumeDomain domain(v, ParticleTransferFunction::everywhere(v));
  const size_t n = 5000;
  ParticleSet ps;
  ps.resize(n);
  const auto sites = domain.spawnSites(n, 3);
  for (size_t i = 0; i < n; ++i) {
    Rng rng(3, i, 1);
    domain.place(ps, i, sites[i], rng);
  }
  std::vector<float> iso(ps.iso.begin(), ps.iso.end());
  std::sort(iso.begin(), iso.end());
  // Coarea with |grad f| = 1: share of particles with iso < s = share of the volume with f < s.
  for (double s : {0.3, 0.6, 0.9, 1.2, 1.5}) {
    const double share = double(std::lower_bound(iso.begin(), iso.end(), float(s)) - iso.begin()) / n;
    EXPECT_NEAR(share, volumeShareBelow(s), 0.02) << "s = " << s;
  }
  // A wide spread: the 1% and 99% quantiles span most of the value range [0, sqrt 3].
  EXPECT_LT(iso[n / 100], 0.35f);
  EXPECT_GT(iso[n - n / 100], 1.45f);
  EXPECT_NEAR(domain.area(), 8.0 / std::sqrt(3.0), 0.05 * 8.0 / std::sqrt(3.0));  // volume / range
}

TEST(AllValuesPtf, SimulatedParticlesStayOnTheirLevelSets) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=40"));
  auto domain = std::make_shared<VolumeDomain>(v, ParticleTransferFunction::everywhere(v));
  SimulationOptions options;
  options.particles = 3000;
  options.lifetime = 0;
  Simulation sim(domain, options);
  for (int s = 0; s < 40; ++s) sim.step();
  const ParticleSet& ps = sim.particles();
  const float voxel = domain->fields().voxel();
  double worst = 0, worstRadius = 0;
  for (size_t i = 0; i < ps.size(); ++i) {
    worst = std::max(worst, domain->surfaceDistance(ps, i));
    // On the sphere of radius iso itself, up to the field smoothing's bias (~ 1 / radius, so away
    // from the cone point at the centre).
    if (ps.iso[i] > 0.4f) worstRadius = std::max(worstRadius, double(std::fabs(ps.position(i).norm() - ps.iso[i])));
  }
  EXPECT_LE(worst, 0.05 * voxel);
  EXPECT_LE(worstRadius, 0.35 * voxel);
  float isoMin = 1e9f, isoMax = -1e9f;
  for (float f : ps.iso) isoMin = std::min(isoMin, f), isoMax = std::max(isoMax, f);
  EXPECT_LT(isoMin, 0.4f);  // density control kept particles on all values
  EXPECT_GT(isoMax, 1.4f);
}

}  // namespace
}  // namespace kinvis
