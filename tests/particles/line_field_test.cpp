// The filling line field (beyond the paper, its Sec. IX limitation): it agrees with the first
// principal direction where that is defined, carries a direction into the umbilic regions of an
// ellipsoid and over the caps of a capsule, and with pcd.fill on the particles there follow it
// while the principal-direction alignment elsewhere stays. The same for level sets
// (particles/level_set_line_field.hpp) on a capsule-shaped level set.
#include <gtest/gtest.h>

#include <cmath>

#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/rules/rules.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "sim_fixture.hpp"

namespace kinvis {
namespace {

using test::builtinDomain;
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

UmbilicRun run(std::shared_ptr<const Domain> domain, float fill, uint64_t seed, const std::vector<std::string>& rules) {
  SimulationOptions options;
  options.particles = 4000;
  options.seed = seed;
  auto sim = std::make_unique<Simulation>(std::move(domain), options);
  sim->setEnabledRules(rules);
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
    const UmbilicRun off = run(builtinDomain(spec), 0, 1, noFlock), on = run(builtinDomain(spec), 1, 1, noFlock);
    EXPECT_GT(on.umbilicConsistency, off.umbilicConsistency + 0.1);
    EXPECT_GT(on.umbilicAlignment, off.umbilicAlignment + 0.05);
    EXPECT_GE(on.pcdAlignment, 0.95 * off.pcdAlignment);
  }
  // With every default rule the flock already carries one direction over the caps (consistency
  // about 0.96 off, 0.84 on: the flock now turns round the poles); the fill makes that direction
  // the shape's (alignment with the field 0.64 -> 0.92) and the alignment elsewhere stays.
  const std::vector<std::string> all{"pcd", "flock", "repel", "density"};
  const UmbilicRun off = run(builtinDomain("builtin:capsule"), 0, 1, all),
                   on = run(builtinDomain("builtin:capsule"), 1, 1, all);
  EXPECT_GT(on.umbilicAlignment, off.umbilicAlignment + 0.15);
  EXPECT_GE(on.pcdAlignment, 0.95 * off.pcdAlignment);
}

/// The level set of a builtin volume at its suggested isovalue, as `--iso` gives it.
std::shared_ptr<const VolumeDomain> levelSetDomain(const std::string& spec) {
  const ScalarVolume volume = makeBuiltinVolume(parseBuiltinSpec(spec));
  const auto [lo, hi] = volume.valueRange();
  return std::make_shared<VolumeDomain>(volume, ParticleTransferFunction::narrow({volume.suggestedIso}, 1e-4 * (hi - lo)));
}

/// Frames with the filling line field at `count` points spread over the domain.
struct SampledField {
  ParticleSet points;
  LocalFrames frames;
};
SampledField sampleField(const Domain& domain, size_t count) {
  SampledField s;
  const std::vector<SpawnSite> sites = domain.spawnSites(count, 3);
  s.points.resize(sites.size());
  for (size_t i = 0; i < sites.size(); ++i) s.points.setPosition(i, sites[i].position);
  s.frames.wantGuide = true;
  domain.sampleFrames(s.points, s.frames);
  return s;
}

TEST(LevelSetLineField, FollowsThePrincipalDirectionWhereDefinedAndFillsTheCaps) {
  // A capsule-shaped level set: on the cylinder the first principal direction runs round it; on
  // the hemispherical caps it is undefined, and the field carries the side's direction over them
  // as circles round the poles.
  const auto domain = levelSetDomain("builtin:capsule-field");
  const SampledField s = sampleField(*domain, 6000);
  double align = 0, around = 0, coherentCaps = 0, confidenceCaps = 0;
  int defined = 0, caps = 0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Vec3f p = s.points.position(i), g = s.frames.guideDirection(i);
    const float cm = s.frames.anisotropy[i];
    if (cm > 0.3f) {
      align += std::abs(g.dot(s.frames.pcd(i)));
      ++defined;
    } else if (cm < 0.1f && std::hypot(p.x(), p.y()) > 0.05f) {
      around += std::abs(g.dot(Vec3f(-p.y(), p.x(), 0).normalized()));
      coherentCaps += s.frames.guide[i];
      confidenceCaps += cm;
      ++caps;
    }
  }
  ASSERT_GT(defined, 1500);
  ASSERT_GT(caps, 1000);
  EXPECT_GT(align / defined, 0.98);
  EXPECT_GT(around / caps, 0.95);
  EXPECT_GT(coherentCaps / caps, 0.3);
  EXPECT_GT(coherentCaps, 3 * confidenceCaps);  // it guides where c_m did not
  std::printf("capsule level set: alignment %.3f where defined, round the caps %.3f, coherence %.3f (c_m %.3f)\n",
              align / defined, around / caps, coherentCaps / caps, confidenceCaps / caps);
}

TEST(LevelSetLineField, NoDirectionOnSphericalLevelSets) {
  const auto domain = levelSetDomain("builtin:sphere-field?n=48");
  const SampledField s = sampleField(*domain, 3000);
  // Curvature is the same every way (c_m about 0): no direction anywhere, so none is made up.
  double coherence = 0;
  for (size_t i = 0; i < s.points.size(); ++i) coherence += s.frames.guide[i];
  EXPECT_LT(coherence / double(s.points.size()), 0.2);
}

TEST(LevelSetLineField, FillGuidesParticlesOverTheCapsAndKeepsAlignmentElsewhere) {
  const std::vector<std::string> noFlock{"pcd", "repel", "density"};
  const auto domain = levelSetDomain("builtin:capsule-field");
  const UmbilicRun off = run(domain, 0, 1, noFlock), on = run(domain, 1, 1, noFlock);
  EXPECT_GT(on.umbilicConsistency, off.umbilicConsistency + 0.1);
  EXPECT_GT(on.umbilicAlignment, off.umbilicAlignment + 0.05);
  EXPECT_GE(on.pcdAlignment, 0.95 * off.pcdAlignment);
  std::printf("capsule level set, fill off / on: consistency on the caps %.3f / %.3f, alignment with the field "
              "%.3f / %.3f, pcd_alignment %.3f / %.3f\n",
              off.umbilicConsistency, on.umbilicConsistency, off.umbilicAlignment, on.umbilicAlignment,
              off.pcdAlignment, on.pcdAlignment);
}

}  // namespace
}  // namespace kinvis
