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

/// How a filling field agrees with the first principal direction where c_m > 0.3, and what it does
/// where c_m < 0.1 off the z axis: its coherence, and its alignment with the circles round the
/// axis (a capsule's caps).
struct Agreement {
  double align = 0, coherentDefined = 0, around = 0, coherentLow = 0, confidenceLow = 0;
  int defined = 0, low = 0;
  void add(const Vec3f& p, float cm, const Vec3f& pcd, const Vec3f& direction, float coherence) {
    if (cm > 0.3f) {
      align += std::abs(direction.dot(pcd));
      coherentDefined += coherence;
      ++defined;
    } else if (cm < 0.1f && std::hypot(p.x(), p.y()) > 0.05f) {
      around += std::abs(direction.dot(Vec3f(-p.y(), p.x(), 0).normalized()));
      coherentLow += coherence;
      confidenceLow += cm;
      ++low;
    }
  }
};

/// The agreement of a mesh's line field, at its vertices.
Agreement meshAgreement(const SurfaceDomain& domain) {
  const VertexCurvature& c = domain.curvature();
  const LineField& field = domain.lineField();
  Agreement a;
  for (int32_t v = 0; v < c.size(); ++v) {
    const LineDirection g = lineDirection(field.tensor[v], field.weight[v], c.normal[v].cast<float>());
    a.add(domain.mesh().positions[v], confidence(c, v), c.d1[v].cast<float>(), g.direction, g.coherence);
  }
  return a;
}

TEST(LineField, FollowsThePrincipalDirectionWhereDefinedAndFillsUmbilicRegions) {
  // Ellipsoid: four umbilic points, c_m falling to 0 around each.
  const Agreement e = meshAgreement(*builtinDomain("builtin:ellipsoid"));
  ASSERT_GT(e.defined, 5000);
  ASSERT_GT(e.low, 100);
  EXPECT_GT(e.align / e.defined, 0.99);
  EXPECT_GT(e.coherentDefined / e.defined, 0.9);
  // Near the umbilics the field guides more than c_m did (both fall to 0 at the points: a line
  // field on a closed surface must have singularities there).
  EXPECT_GT(e.coherentLow, 3 * e.confidenceLow);

  // Capsule: no principal direction on its hemispherical caps; the field carries the side's
  // circumferential direction over them as circles round the poles.
  const Agreement c = meshAgreement(*builtinDomain("builtin:capsule"));
  ASSERT_GT(c.low, 1000);
  EXPECT_GT(c.around / c.low, 0.98);
  EXPECT_GT(c.coherentLow / c.low, 0.3);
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

// The mean of three seeds' runs: where the particles settle over umbilic regions varies from seed
// to seed, enough for one seed's margins to fail with the feature working (below).
UmbilicRun meanOfSeeds(const char* spec, float fill, const std::vector<std::string>& rules) {
  UmbilicRun mean;
  for (uint64_t seed : {1, 2, 3}) {
    const UmbilicRun r = run(builtinDomain(spec), fill, seed, rules);
    mean.umbilicConsistency += r.umbilicConsistency / 3;
    mean.umbilicAlignment += r.umbilicAlignment / 3;
    mean.pcdAlignment += r.pcdAlignment / 3;
  }
  return mean;
}

TEST(LineField, FillGuidesParticlesWherePcdCannotAndKeepsAlignmentElsewhere) {
  // Without flocking, particles in umbilic regions lost guidance: they wander (low consistency).
  // With pcd.fill they follow the field there; the principal-direction alignment elsewhere stays.
  // Over seeds 1-6, consistency off/on: ellipsoid 0.19-0.40 / 0.37-0.52 (seed 4 alone would fail
  // the margin), capsule 0.15-0.18 / 0.41-0.67.
  const std::vector<std::string> noFlock{"pcd", "repel", "density"};
  for (const char* spec : {"builtin:ellipsoid", "builtin:capsule"}) {
    SCOPED_TRACE(spec);
    const UmbilicRun off = meanOfSeeds(spec, 0, noFlock), on = meanOfSeeds(spec, 1, noFlock);
    EXPECT_GT(on.umbilicConsistency, off.umbilicConsistency + 0.1);
    EXPECT_GT(on.umbilicAlignment, off.umbilicAlignment + 0.05);
    EXPECT_GE(on.pcdAlignment, 0.95 * off.pcdAlignment);
  }
}

TEST(LineField, FillTurnsTheFlocksDirectionOverTheCapsToTheShapes) {
  // With every default rule the flock already carries one direction over the caps; the fill
  // makes that direction the shape's and the alignment elsewhere stays. Alignment with the field
  // over seeds 1-6: off 0.67-0.84, on 0.90-0.95 (one seed's margin of 0.15 failed on two of six).
  const std::vector<std::string> all{"pcd", "flock", "repel", "density"};
  const UmbilicRun off = meanOfSeeds("builtin:capsule", 0, all), on = meanOfSeeds("builtin:capsule", 1, all);
  EXPECT_GT(on.umbilicAlignment, 0.88);
  EXPECT_GT(on.umbilicAlignment, off.umbilicAlignment + 0.1);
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
  const SampledField s = sampleField(*levelSetDomain("builtin:capsule-field"), 6000);
  Agreement a;
  for (size_t i = 0; i < s.points.size(); ++i)
    a.add(s.points.position(i), s.frames.anisotropy[i], s.frames.pcd(i), s.frames.guideDirection(i), s.frames.guide[i]);
  ASSERT_GT(a.defined, 1500);
  ASSERT_GT(a.low, 1000);
  EXPECT_GT(a.align / a.defined, 0.98);
  EXPECT_GT(a.around / a.low, 0.95);
  EXPECT_GT(a.coherentLow / a.low, 0.3);
  EXPECT_GT(a.coherentLow, 3 * a.confidenceLow);  // it guides where c_m did not
  std::printf("capsule level set: alignment %.3f where defined, round the caps %.3f, coherence %.3f (c_m %.3f)\n",
              a.align / a.defined, a.around / a.low, a.coherentLow / a.low, a.confidenceLow / a.low);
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
