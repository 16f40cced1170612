// The filling line field (beyond the paper, its Sec. IX limitation): it agrees with the first
// principal direction where that is defined, carries a direction into the umbilic regions of an
// ellipsoid and over the caps of a capsule, and with pcd.fill on the particles there follow it
// while the principal-direction alignment elsewhere stays.
#include <gtest/gtest.h>

#include <cmath>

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
  // Ellipsoid: four umbilic points, c_m falling to 0 around each.
  const auto ellipsoid = builtinDomain("builtin:ellipsoid");
  const VertexCurvature& c = ellipsoid->curvature();
  const LineField& field = ellipsoid->lineField();
  double align = 0, coherentDefined = 0, coherentUmbilic = 0, confidenceUmbilic = 0;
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
      confidenceUmbilic += cm;
      ++umbilic;
    }
  }
  ASSERT_GT(defined, 5000);
  ASSERT_GT(umbilic, 100);
  EXPECT_GT(align / defined, 0.99);
  EXPECT_GT(coherentDefined / defined, 0.9);
  // Near the umbilics the field guides more than c_m did (both fall to 0 at the points: a line
  // field on a closed surface must have singularities there).
  EXPECT_GT(coherentUmbilic, 3 * confidenceUmbilic);

  // Capsule: no principal direction on its hemispherical caps; the field carries the side's
  // circumferential direction over them as circles round the poles.
  const auto capsule = builtinDomain("builtin:capsule");
  const VertexCurvature& cc = capsule->curvature();
  const LineField& capField = capsule->lineField();
  double around = 0, coherentCaps = 0;
  int caps = 0;
  for (int32_t v = 0; v < cc.size(); ++v) {
    const Vec3f p = capsule->mesh().positions[v];
    if (confidence(cc, v) >= 0.1f || std::hypot(p.x(), p.y()) < 0.05f) continue;
    const LineDirection g = lineDirection(capField.tensor[v], capField.weight[v], cc.normal[v].cast<float>());
    around += std::abs(g.direction.dot(Vec3f(-p.y(), p.x(), 0).normalized()));
    coherentCaps += g.coherence;
    ++caps;
  }
  ASSERT_GT(caps, 1000);
  EXPECT_GT(around / caps, 0.98);
  EXPECT_GT(coherentCaps / caps, 0.3);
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
  double umbilicAlignment = 0;    // mean |d . g| there, g the filling line field
  double pcdAlignment = 0;        // the metric: where c_m > 0.2
};

UmbilicRun run(const std::string& spec, float fill, uint64_t seed, const std::vector<std::string>& rules) {
  auto sim = makeSim(spec, 4000, rules, seed);
  static_cast<PcdRule*>(sim->rule("pcd"))->fill = fill;
  runFor(*sim, 300);
  UmbilicRun r;
  const int samples = 10;
  LocalFrames guide;
  guide.wantGuide = true;
  for (int k = 0; k < samples; ++k) {
    const SimulationMetrics m = runFor(*sim, 30);
    r.pcdAlignment += m.pcdAlignment / samples;
    const ParticleSet& p = sim->particles();
    const NeighborSums& s = sim->neighbors();
    sim->domain().sampleFrames(p, guide);
    double sum = 0, align = 0;
    int count = 0, inside = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (sim->frames().anisotropy[i] >= 0.2f) continue;
      align += std::abs(p.direction(i).dot(guide.guideDirection(i)));
      ++inside;
      const Vec3f f(s.fx[i], s.fy[i], s.fz[i]);
      if (!(f.norm() > 0)) continue;
      sum += p.direction(i).dot(f.normalized());
      ++count;
    }
    r.umbilicConsistency += (count ? sum / count : 0) / samples;
    r.umbilicAlignment += (inside ? align / inside : 0) / samples;
  }
  return r;
}

TEST(LineField, FillGuidesParticlesWherePcdCannotAndKeepsAlignmentElsewhere) {
  // Without flocking, particles in umbilic regions lost guidance: they wander (low consistency).
  // With pcd.fill they follow the field there; the principal-direction alignment elsewhere stays.
  const std::vector<std::string> noFlock{"pcd", "repel", "density"};
  for (const char* spec : {"builtin:ellipsoid", "builtin:capsule"}) {
    SCOPED_TRACE(spec);
    const UmbilicRun off = run(spec, 0, 1, noFlock), on = run(spec, 1, 1, noFlock);
    EXPECT_GT(on.umbilicConsistency, off.umbilicConsistency + 0.1);
    EXPECT_GT(on.umbilicAlignment, off.umbilicAlignment + 0.05);
    EXPECT_GE(on.pcdAlignment, 0.95 * off.pcdAlignment);
  }
  // With every default rule the flock already carries one direction over the caps (consistency
  // about 0.96 off, 0.84 on: the flock now turns round the poles); the fill makes that direction
  // the shape's (alignment with the field 0.64 -> 0.92) and the alignment elsewhere stays.
  const std::vector<std::string> all{"pcd", "flock", "repel", "density"};
  const UmbilicRun off = run("builtin:capsule", 0, 1, all), on = run("builtin:capsule", 1, 1, all);
  EXPECT_GT(on.umbilicAlignment, off.umbilicAlignment + 0.15);
  EXPECT_GE(on.pcdAlignment, 0.95 * off.pcdAlignment);
}

}  // namespace
}  // namespace kinvis
