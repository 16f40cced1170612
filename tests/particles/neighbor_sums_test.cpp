// The neighbour pass against brute force over every pair: flocking sums, repulsion, density and
// the nearest neighbour as documented in rule.hpp (NeighborSums), on a sphere level set where
// every pair within the radius counts as surface neighbours.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/volume_domain.hpp"

namespace kinvis {
namespace {

TEST(NeighborSums, MatchTheSumsOverEveryPair) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=48"));
  auto domain = std::make_shared<VolumeDomain>(v, ParticleTransferFunction::narrow({0.6}, 1e-5));
  SimulationOptions options;
  options.particles = 3000;
  Simulation sim(domain, options);
  for (int s = 0; s < 20; ++s) sim.step();  // some structure: flocks, gaps, close pairs
  sim.refresh();

  const ParticleSet& p = sim.particles();
  const NeighborSums& sums = sim.neighbors();
  const double s = sim.spacing(), flockR = options.flockRadius * s, repelR = options.repelRadius * s;
  const double soft2 = 1e-4 * s * s;
  size_t withNeighbours = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    double fx = 0, fy = 0, fz = 0, ws = 0, rx = 0, ry = 0, rz = 0, dens = 0;
    double nearest = std::numeric_limits<double>::infinity(), scale = 0;
    for (size_t j = 0; j < p.size(); ++j) {
      const double ex = double(p.px[j]) - p.px[i], ey = double(p.py[j]) - p.py[i], ez = double(p.pz[j]) - p.pz[i];
      const double d2 = ex * ex + ey * ey + ez * ez;
      if (!(d2 > 0)) continue;
      const double r = std::sqrt(d2);
      nearest = std::min(nearest, r);
      if (r < flockR) {
        const double w = 1 - r / flockR;
        fx += w * p.dx[j], fy += w * p.dy[j], fz += w * p.dz[j], ws += w;
        dens += (1 - d2 / (flockR * flockR)) * (1 - d2 / (flockR * flockR));
      }
      if (r < repelR) {
        const double inv = s * s / std::pow(d2 + soft2, 1.5);
        rx -= inv * ex, ry -= inv * ey, rz -= inv * ez;
        scale += inv * r;
      }
    }
    withNeighbours += ws > 0;
    const double tol = 1e-3 * (1 + ws);  // float sums of a few dozen terms
    EXPECT_NEAR(sums.wsum[i], ws, tol) << i;
    EXPECT_NEAR(sums.fx[i], fx, tol) << i;
    EXPECT_NEAR(sums.fy[i], fy, tol) << i;
    EXPECT_NEAR(sums.fz[i], fz, tol) << i;
    EXPECT_NEAR(sums.density[i], dens, tol) << i;
    const double rtol = 1e-4 * (1 + scale);
    EXPECT_NEAR(sums.rx[i], rx, rtol) << i;
    EXPECT_NEAR(sums.ry[i], ry, rtol) << i;
    EXPECT_NEAR(sums.rz[i], rz, rtol) << i;
    if (nearest < flockR) {
      EXPECT_NEAR(sums.nearest[i], nearest, 1e-5 * s) << i;
    }
  }
  EXPECT_GT(withNeighbours, p.size() * 9 / 10);
}

}  // namespace
}  // namespace kinvis
