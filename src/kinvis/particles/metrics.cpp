#include "kinvis/particles/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace kinvis {

SimulationMetrics measure(Simulation& sim) {
  sim.refresh();
  const ParticleSet& p = sim.particles();
  const LocalFrames& fr = sim.frames();
  const NeighborSums& s = sim.neighbors();
  const Domain& domain = sim.domain();
  SimulationMetrics m;
  m.particles = p.size();
  m.steps = sim.stepCount();
  double alignSum = 0, consistSum = 0, nnSum = 0, nnSum2 = 0;
  size_t consistCount = 0, nnCount = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3f pos = p.position(i), d = p.direction(i);
    if (!pos.allFinite() || !d.allFinite()) {
      ++m.nanCount;
      continue;
    }
    m.speedError = std::max(m.speedError, double(std::abs(d.norm() - 1.f)));
    m.surfaceDistanceMax = std::max(m.surfaceDistanceMax, domain.surfaceDistance(p, i));
    if (fr.anisotropy[i] > 0.2f) {
      alignSum += std::abs(d.dot(fr.pcd(i)));
      ++m.pcdSamples;
    }
    const Vec3f f(s.fx[i], s.fy[i], s.fz[i]);
    if (s.wsum[i] > 0 && f.norm() > 0) {
      consistSum += d.dot(f.normalized());
      ++consistCount;
    }
    if (std::isfinite(s.nearest[i])) {
      nnSum += s.nearest[i];
      nnSum2 += double(s.nearest[i]) * s.nearest[i];
      ++nnCount;
    }
  }
  m.surfaceDistanceMaxRel = m.surfaceDistanceMax / std::max(1e-30f, domain.bounds().diagonal());
  m.pcdAlignment = m.pcdSamples ? alignSum / m.pcdSamples : 0;
  m.directionConsistency = consistCount ? consistSum / consistCount : 0;
  // Quarters by area: the quartiles of |k1| over the spawn sites, which are uniform by area.
  std::vector<float> k1 = sim.siteCurvatures();
  if (k1.size() >= 4) {
    std::nth_element(k1.begin(), k1.begin() + k1.size() / 4, k1.end());
    const float low = k1[k1.size() / 4];
    std::nth_element(k1.begin(), k1.begin() + 3 * k1.size() / 4, k1.end());
    const float high = k1[3 * k1.size() / 4];
    if (high > 1.01f * low) {
      size_t inLow = 0, inHigh = 0;
      for (size_t i = 0; i < p.size(); ++i) {
        const float k = std::abs(fr.k1[i]);
        inLow += k <= low;
        inHigh += k >= high;
      }
      m.curvatureDensityRatio = double(inLow) / double(std::max<size_t>(inHigh, 1));
    }
  }
  if (nnCount > 1) {
    m.nnDistanceMean = nnSum / nnCount;
    const double var = std::max(0.0, nnSum2 / nnCount - m.nnDistanceMean * m.nnDistanceMean);
    m.nnDistanceCv = std::sqrt(var) / m.nnDistanceMean;
  }
  return m;
}

double meanDirectionAlong(const ParticleSet& p, const Vec3f& axis) {
  const Vec3f a = axis.normalized();
  double sum = 0;
  size_t count = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3f d = p.direction(i);
    if (!d.allFinite()) continue;
    sum += d.dot(a);
    ++count;
  }
  return count ? sum / double(count) : 0;
}

}  // namespace kinvis
