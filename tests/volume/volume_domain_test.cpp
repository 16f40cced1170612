// VolumeDomain: the level-set constraint (Sec. IV-A, Eq. 1), coarea spawning by the PTF (IV-D),
// sheet labels, world-space behaviour independent of spacing and direction cosines, and an owned box.
#include <gtest/gtest.h>

#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/volume_domain.hpp"

namespace kinvis {
namespace {

constexpr double kPi = 3.14159265358979;

ParticleSet spawn(const VolumeDomain& domain, size_t n, uint64_t seed) {
  ParticleSet ps;
  ps.resize(n);
  const auto sites = domain.spawnSites(n, seed);
  for (size_t i = 0; i < n; ++i) {
    Rng rng(seed, i, 99);
    domain.place(ps, i, sites[i], rng);
    ps.id[i] = uint32_t(i);
  }
  return ps;
}

double maxSurfaceDistance(const VolumeDomain& d, const ParticleSet& ps) {
  double m = 0;
  for (size_t i = 0; i < ps.size(); ++i) m = std::max(m, d.surfaceDistance(ps, i));
  return m;
}

TEST(VolumeDomain, ParticlesStayOnTheirLevelSetOver10kSteps) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:torus-field?n=48"));
  const VolumeDomain domain(v, ParticleTransferFunction::narrow({0.25}, 1e-5));
  ParticleSet ps = spawn(domain, 200, 1);
  const float voxel = domain.fields().voxel();
  const float speed = 0.5f * voxel;
  double worst = maxSurfaceDistance(domain, ps);
  LocalFrames frames;
  for (int step = 0; step < 10000; ++step) {
    const ParticleSet before = ps;
    // Turn directions a little about the normal each step (as the rules do: they keep D tangent)
    // so particles cover the surface, not one geodesic.
    domain.sampleFrames(ps, frames);
    for (size_t i = 0; i < ps.size(); ++i) {
      const Vec3f d = ps.direction(i);
      ps.setDirection(i, (d + 0.05f * frames.normal(i).cross(d)).normalized());
    }
    domain.advance(ps, speed);
    if (step % 500 == 0 || step == 9999) {
      worst = std::max(worst, maxSurfaceDistance(domain, ps));
      for (size_t i = 0; i < ps.size(); ++i) {
        EXPECT_NEAR(ps.direction(i).norm(), 1.f, 1e-4f);
        // Constant 3-D speed: the chord is the step minus the small projection correction.
        EXPECT_NEAR((ps.position(i) - before.position(i)).norm(), speed, 0.05f * speed);
      }
    }
  }
  EXPECT_LE(worst, 0.05 * voxel);
  // Still on the torus itself, not only on the field's level set.
  for (size_t i = 0; i < ps.size(); ++i) {
    const Vec3f p = ps.position(i);
    EXPECT_NEAR(std::hypot(std::hypot(p.x(), p.y()) - 0.55f, p.z()), 0.25f, 0.2f * voxel);  // smoothing bias
  }
}

TEST(VolumeDomain, DirectionsAreTangent) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:orbital?n=48"));
  const VolumeDomain domain(v, ParticleTransferFunction::narrow({0.3}, 1e-5));
  ParticleSet ps = spawn(domain, 500, 2);
  for (int s = 0; s < 20; ++s) domain.advance(ps, 0.5f * domain.fields().voxel());
  LocalFrames frames;
  domain.sampleFrames(ps, frames);
  for (size_t i = 0; i < ps.size(); ++i) {
    EXPECT_NEAR(ps.direction(i).dot(frames.normal(i)), 0.f, 1e-3f);
    EXPECT_NEAR(frames.pcd(i).dot(frames.normal(i)), 0.f, 1e-3f);
    EXPECT_GE(frames.anisotropy[i], 0.f);
    EXPECT_LE(frames.anisotropy[i], 1.f);
    EXPECT_GE(std::fabs(frames.k1[i]), std::fabs(frames.k2[i]));
  }
}

TEST(VolumeDomain, SpawningIsUniformByAreaAcrossTwoLevelSets) {
  // Two PTF peaks (Fig. 9): nested spheres of radius 0.3 and 0.6. Equal PTF weight means equal
  // density per area, so the inner sphere gets 0.3^2 / (0.3^2 + 0.6^2) = 20% of the particles.
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=64"));
  const VolumeDomain domain(v, ParticleTransferFunction::narrow({0.3, 0.6}, 1e-5));
  EXPECT_NEAR(domain.area(), 4 * kPi * (0.09 + 0.36), 0.03 * 4 * kPi * 0.45);
  const size_t n = 20000;
  const auto sites = domain.spawnSites(n, 7);
  size_t inner = 0;
  std::vector<int> zbins(10, 0);
  for (const auto& s : sites) {
    const float r = s.position.norm();
    ASSERT_TRUE(std::fabs(r - 0.3f) < 0.01f || std::fabs(r - 0.6f) < 0.01f) << r;
    EXPECT_TRUE(std::fabs(s.u - 0.3f) < 1e-4f || std::fabs(s.u - 0.6f) < 1e-4f);
    if (r < 0.45f) {
      ++inner;
    } else {
      // Archimedes: uniform area on a sphere = uniform z.
      zbins[std::min(9, int((s.position.z() / r + 1) * 5))]++;
    }
  }
  EXPECT_NEAR(double(inner) / n, 0.2, 0.015);
  const double expected = double(n - inner) / 10;
  for (int b : zbins) EXPECT_NEAR(b, expected, 0.12 * expected);
  // Deterministic in the seed.
  const auto again = domain.spawnSites(100, 7);
  for (size_t i = 0; i < 100; ++i) EXPECT_EQ(again[i].position, sites[i].position);
}

TEST(VolumeDomain, SheetLabelsSeparateLevelSetsAndOppositeSides) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=32"));
  const VolumeDomain domain(v, ParticleTransferFunction::narrow({0.3, 0.6}, 1e-5));
  ParticleSet ps;
  ps.resize(4);
  const Vec3f pts[4] = {{0.3f, 0, 0}, {0.6f, 0, 0}, {0.6f, 0.05f, 0}, {-0.6f, 0, 0}};
  const float isos[4] = {0.3f, 0.6f, 0.6f, 0.6f};
  for (int i = 0; i < 4; ++i) ps.setPosition(i, pts[i]), ps.setDirection(i, Vec3f::UnitZ()), ps.iso[i] = isos[i];
  domain.advance(ps, 0.f);  // projects onto the level sets and records the gradient classes
  const std::shared_ptr<const Sheets> sheets = domain.sheets(0.1f);
  std::vector<uint32_t> labels;
  sheets->label(ps, labels);
  EXPECT_FALSE(sheets->touch(labels[0], labels[1]));  // nested level sets
  EXPECT_EQ(labels[1], labels[2]);                         // same sheet, nearby
  EXPECT_TRUE(sheets->touch(labels[1], labels[2]));
  EXPECT_FALSE(sheets->touch(labels[1], labels[3]));  // opposite gradients
  // Neighbouring gradient classes on one level set still touch (+x and +y near the diagonal).
  ps.setPosition(0, Vec3f(0.43f, 0.42f, 0)), ps.setPosition(1, Vec3f(0.42f, 0.43f, 0));
  ps.iso[0] = ps.iso[1] = 0.6f;
  domain.advance(ps, 0.f);
  sheets->label(ps, labels);
  EXPECT_NE(labels[0], labels[1]);
  EXPECT_TRUE(sheets->touch(labels[0], labels[1]));
}

// Anisotropic spacing and rotated direction cosines give the same world-space behaviour as the
// equivalent isotropic, axis-aligned grid.
TEST(VolumeDomain, AnisotropicRotatedGridMatchesIsotropicInWorldSpace) {
  const auto torus = [](const Vec3d& p) { return std::hypot(std::hypot(p.x(), p.y()) - 0.55, p.z()); };
  const double h = 2.0 / 63;
  const ScalarVolume iso = sampleVolume(torus, Vec3i(64, 64, 64), Vec3d(h, h, h), Vec3d(-1, -1, -1), "iso");
  ScalarVolume aniso = sampleVolume(torus, Vec3i(64, 43, 32), Vec3d(h, 1.5 * h, 2 * h), Vec3d(0, 0, 0), "aniso");
  // Rotate the grid about its centre, then resample the same world field.
  aniso.direction = Eigen::AngleAxisd(0.6, Vec3d(1, 1, 0.3).normalized()).toRotationMatrix();
  const Vec3d centreIdx = 0.5 * (aniso.dims - Vec3i::Ones()).cast<double>();
  aniso.origin = -aniso.direction * centreIdx.cwiseProduct(aniso.spacing);
  for (int k = 0; k < aniso.dims.z(); ++k)
    for (int j = 0; j < aniso.dims.y(); ++j)
      for (int i = 0; i < aniso.dims.x(); ++i)
        aniso.values[aniso.linear(i, j, k)] = float(torus(aniso.worldFromIndex(Vec3d(i, j, k))));
  const VolumeDomain a(iso, ParticleTransferFunction::narrow({0.25}, 1e-5));
  const VolumeDomain b(aniso, ParticleTransferFunction::narrow({0.25}, 1e-5));
  const double area = 4 * kPi * kPi * 0.55 * 0.25;
  EXPECT_NEAR(a.area(), area, 0.03 * area);
  EXPECT_NEAR(b.area(), area, 0.03 * area);
  // Same particles in world space: same frames, same motion.
  ParticleSet pa = spawn(a, 300, 3);
  ParticleSet pb = pa;
  LocalFrames fa, fb;
  a.sampleFrames(pa, fa);
  b.sampleFrames(pb, fb);
  int pcdAgree = 0, strong = 0;
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_GT(fa.normal(i).dot(fb.normal(i)), 0.999f);
    EXPECT_NEAR(fa.k1[i], fb.k1[i], 0.05f * std::fabs(fa.k1[i]));
    if (fa.anisotropy[i] > 0.2f) {
      ++strong;
      if (std::fabs(fa.pcd(i).dot(fb.pcd(i))) > 0.995f) ++pcdAgree;
    }
  }
  EXPECT_GE(pcdAgree, strong * 95 / 100);
  for (int s = 0; s < 200; ++s) {
    a.advance(pa, 0.01f);
    b.advance(pb, 0.01f);
  }
  double meanDiff = 0;
  for (size_t i = 0; i < pa.size(); ++i) meanDiff += (pa.position(i) - pb.position(i)).norm();
  EXPECT_LT(meanDiff / pa.size(), 0.02);  // 2 world units travelled, tracks still together
  EXPECT_LE(maxSurfaceDistance(b, pb), 0.05 * b.fields().voxel());
}

TEST(VolumeDomain, RejectsAPtfThatSelectsNothing) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=16"));
  EXPECT_THROW(VolumeDomain(v, ParticleTransferFunction::narrow({5.0}, 1e-3)), InputError);
  EXPECT_THROW(makeParticleTf(v, {5.0}, ""), InputError);
  const auto ptf = makeParticleTf(v, {}, "");  // default: the suggested isovalue
  EXPECT_EQ(ptf.bandOf(0.6), 0);
}

// One piece's owned box (docs/paraview.md): births and moves stay in it, and two boxes that split
// the volume share its level-set area, cells cut by the split counting by their share.
TEST(VolumeDomain, AnOwnedBoxHoldsBirthsAndMovesAndTheHalvesShareTheArea) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:torus-field?n=48"));
  const auto ptf = ParticleTransferFunction::narrow({0.25}, 1e-5);
  const VolumeDomain whole(v, ptf);
  Box3 lower = v.bounds(), upper = v.bounds();
  lower.hi.z() = upper.lo.z() = v.bounds().center().z() + 0.3f * float(v.minSpacing());  // cuts a cell
  const VolumeDomain lowerDomain(v, ptf, {}, lower), upperDomain(v, ptf, {}, upper);
  EXPECT_NEAR(lowerDomain.area() + upperDomain.area(), whole.area(), 1e-6 * whole.area());
  EXPECT_NEAR(lowerDomain.area(), upperDomain.area(), 0.1 * whole.area());
  EXPECT_FLOAT_EQ(lowerDomain.bounds().hi.z(), lower.hi.z());
  ParticleSet ps = spawn(lowerDomain, 300, 4);
  const float speed = 0.5f * lowerDomain.fields().voxel();
  LocalFrames frames;
  size_t nearCut = 0;
  for (int step = 0; step <= 2000; ++step) {
    for (size_t i = 0; i < ps.size(); ++i) {
      ASSERT_LE(ps.position(i).z(), lower.hi.z() + 1e-5f) << "step " << step;
      nearCut += lower.hi.z() - ps.position(i).z() < 2 * speed;
    }
    lowerDomain.sampleFrames(ps, frames);
    for (size_t i = 0; i < ps.size(); ++i) {
      const Vec3f d = ps.direction(i);
      ps.setDirection(i, (d + 0.05f * frames.normal(i).cross(d)).normalized());
    }
    lowerDomain.advance(ps, speed);
  }
  EXPECT_GT(nearCut, 0u);  // they reach the box's face and turn back there
  EXPECT_LT(maxSurfaceDistance(lowerDomain, ps), 0.01 * lowerDomain.fields().voxel());
  // The same PTF on the same fields keeps the box.
  EXPECT_FLOAT_EQ(lowerDomain.withPtf(ptf)->area(), lowerDomain.area());
  Box3 away;
  away.extend(v.bounds().hi + Vec3f::Constant(1));
  away.extend(v.bounds().hi + Vec3f::Constant(2));
  EXPECT_THROW(VolumeDomain(v, ptf, {}, away), InputError);
}

}  // namespace
}  // namespace kinvis
