// The filling line field (beyond the paper, its Sec. IX limitation): it agrees with the first
// principal direction where that is defined, carries a coherent direction into the umbilic
// regions of an ellipsoid, and with pcd.fill on the particles there flow more consistently while
// the principal-direction alignment elsewhere stays.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "kinvis/particles/rules/rules.hpp"
#include "sim_fixture.hpp"

namespace kinvis {
namespace {

using test::builtinDomain;
using test::makeSim;
using test::runFor;

float confidence(const VertexCurvature& c, int32_t v) {
  const double a1 = std::abs(c.k1[v]), a2 = std::abs(c.k2[v]);
  return float((a1 - a2) / (a1 + a2 + 1e-9));
}

TEST(LineField, FollowsThePrincipalDirectionWhereDefinedAndFillsUmbilicRegions) {
  const auto domain = builtinDomain("builtin:ellipsoid");
  const VertexCurvature& c = domain->curvature();
  const LineField& field = domain->lineField();
  double align = 0, coherentDefined = 0, coherentUmbilic = 0;
  int defined = 0, umbilic = 0;
  for (int32_t v = 0; v < c.size(); ++v) {
    const LineDirection g = lineDirection(field.tensor[v], field.weight[v], c.normal[v].cast<float>());
    const float cm = confidence(c, v);
    if (cm > 0.3f) {
      align += std::abs(g.direction.dot(c.d1[v].cast<float>()));
      coherentDefined += g.coherence;
      ++defined;
    } else if (cm < 0.1f) {
      coherentUmbilic += g.coherence;
      ++umbilic;
    }
  }
  ASSERT_GT(defined, 1000);
  ASSERT_GT(umbilic, 100);  // four umbilic regions
  EXPECT_GT(align / defined, 0.98);
  EXPECT_GT(coherentDefined / defined, 0.9);
  // Where the principal direction is undefined the field still has one (the particles' guidance
  // there was c_m < 0.1; the field's singular points, one inside each region, keep it below 1).
  EXPECT_GT(coherentUmbilic / umbilic, 0.5);
}

TEST(LineField, NoDirectionOnASphere) {
  // Curvature is the same every way: no direction anywhere, so none is made up.
  const auto domain = builtinDomain("builtin:sphere?amp=0&n=24");
  const LineField& field = domain->lineField();
  const VertexCurvature& c = domain->curvature();
  double coherence = 0;
  for (int32_t v = 0; v < c.size(); ++v)
    coherence += lineDirection(field.tensor[v], field.weight[v], c.normal[v].cast<float>()).coherence;
  EXPECT_LT(coherence / c.size(), 0.2);
}

struct UmbilicRun {
  double umbilicConsistency = 0;  // direction consistency of the particles with c_m < 0.2
  double pcdAlignment = 0;        // the metric: where c_m > 0.2
};

UmbilicRun run(float fill, uint64_t seed) {
  auto sim = makeSim("builtin:ellipsoid", 4000, {"pcd", "flock", "repel", "density"}, seed);
  static_cast<PcdRule*>(sim->rule("pcd"))->fill = fill;
  runFor(*sim, 300);
  UmbilicRun r;
  const int samples = 10;
  for (int k = 0; k < samples; ++k) {
    const SimulationMetrics m = runFor(*sim, 30);
    r.pcdAlignment += m.pcdAlignment / samples;
    const ParticleSet& p = sim->particles();
    const NeighborSums& s = sim->neighbors();
    double sum = 0;
    int count = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      const Vec3f f(s.fx[i], s.fy[i], s.fz[i]);
      if (sim->frames().anisotropy[i] >= 0.2f || !(f.norm() > 0)) continue;
      sum += p.direction(i).dot(f.normalized());
      ++count;
    }
    r.umbilicConsistency += (count ? sum / count : 0) / samples;
  }
  std::printf("fill %.1f seed %llu: umbilic consistency %.3f, pcd_alignment %.3f\n", fill,
              (unsigned long long)seed, r.umbilicConsistency, r.pcdAlignment);
  return r;
}

TEST(LineField, FillRaisesConsistencyNearUmbilicsAndKeepsAlignmentElsewhere) {
  UmbilicRun off, on;
  for (uint64_t seed : {1, 2}) {
    const UmbilicRun a = run(0, seed), b = run(1, seed);
    off.umbilicConsistency += a.umbilicConsistency / 2, off.pcdAlignment += a.pcdAlignment / 2;
    on.umbilicConsistency += b.umbilicConsistency / 2, on.pcdAlignment += b.pcdAlignment / 2;
  }
  EXPECT_GT(on.umbilicConsistency, off.umbilicConsistency + 0.03);
  EXPECT_GE(on.pcdAlignment, 0.95 * off.pcdAlignment);
}

}  // namespace
}  // namespace kinvis
