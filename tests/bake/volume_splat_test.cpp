// Splatting volume particle frames (Sec. V-B): the particle grid sits on the volume's world box
// (anisotropic spacing included), a particle lights the voxel at its position, the ball has the
// radius asked for, and particles outside the grid are ignored; the parallel splat equals a
// serial reference.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "kinvis/bake/volume_splat.hpp"
#include "kinvis/core/rng.hpp"
#include "kinvis/data/builtin_volumes.hpp"

namespace kinvis {
namespace {

/// A 20 x 30 x 10 volume with spacing 0.1, 0.05, 0.2 (world box 1.9 x 1.45 x 1.8).
ScalarVolume anisotropicVolume() {
  return sampleVolume([](const Vec3d& p) { return p.x(); }, Vec3i(20, 30, 10), Vec3d(0.1, 0.05, 0.2),
                      Vec3d(-1, 0.5, 2), "anisotropic");
}

ParticleSet particlesAt(const std::vector<Vec3f>& positions) {
  ParticleSet ps;
  ps.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) ps.setPosition(i, positions[i]);
  return ps;
}

/// Serial reference: every voxel against every particle.
std::vector<uint8_t> naiveSplat(const ParticleSet& ps, const ParticleVolumeGrid& g, float r) {
  std::vector<uint8_t> out(g.voxelCount(), 0);
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i)
        for (size_t p = 0; p < ps.size(); ++p) {
          const float q = (Vec3f(float(i), float(j), float(k)) - g.gridFromWorld(ps.position(p))).squaredNorm() / (r * r);
          if (!(q < 1)) continue;
          const uint8_t v = uint8_t(std::lround(255 * (1 - q) * (1 - q)));
          out[g.linear(i, j, k)] = std::max(out[g.linear(i, j, k)], v);
        }
  return out;
}

TEST(ParticleVolumeGrid, CoversTheVolumesWorldBoxWithIsotropicVoxels) {
  const ScalarVolume v = anisotropicVolume();
  const ParticleVolumeGrid g = particleGridFor(v, 38);
  const Box3 vb = v.bounds(), tb = g.textureBox();
  EXPECT_NEAR(g.voxelSize, 1.9f / 38, 1e-6f);  // x is the longest side
  EXPECT_EQ(g.dims, Vec3i(38, 29, 36));
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(tb.lo[a], vb.lo[a] + 1e-5f);  // covers the box...
    EXPECT_GE(tb.hi[a], vb.hi[a] - 1e-5f);
    EXPECT_LT(vb.lo[a] - tb.lo[a] + tb.hi[a] - vb.hi[a], g.voxelSize + 1e-5f);  // ...by under a voxel
    EXPECT_NEAR(tb.center()[a], vb.center()[a], 1e-5f);
  }
  // Round trip, and a sample of the volume maps to the grid voxel at the same world place.
  const Vec3f p = v.worldFromIndex(Vec3d(13, 7, 4)).cast<float>();  // (0.3, 0.85, 2.8)
  EXPECT_LT((g.worldFromGrid(g.gridFromWorld(p)) - p).norm(), 1e-5f);
  const Vec3f ijk = g.gridFromWorld(p);
  EXPECT_NEAR(ijk.x(), (0.3f - tb.lo.x()) / g.voxelSize - 0.5f, 1e-3f);
  EXPECT_NEAR(ijk.y(), (0.85f - tb.lo.y()) / g.voxelSize - 0.5f, 1e-3f);
  EXPECT_NEAR(ijk.z(), (2.8f - tb.lo.z()) / g.voxelSize - 0.5f, 1e-3f);
}

TEST(SplatParticles, AParticleLightsTheVoxelAtItsWorldPosition) {
  const ScalarVolume v = anisotropicVolume();
  const ParticleVolumeGrid g = particleGridFor(v, 38);
  // A particle on the voxel centre (10, 7, 20) gives 255 there; one at a volume sample lights the
  // grid voxel nearest to that world position brightest.
  const Vec3f onCentre = g.worldFromGrid(Vec3f(10, 7, 20));
  const Vec3f onSample = v.worldFromIndex(Vec3d(3, 25, 8)).cast<float>();
  std::vector<uint8_t> out(g.voxelCount(), 7);
  splatParticles(particlesAt({onCentre, onSample}), g, 2.0f, out.data());
  EXPECT_EQ(out[g.linear(10, 7, 20)], 255);
  EXPECT_EQ(out[g.linear(11, 7, 20)], 143);  // 255 (1 - 1/4)^2 one voxel away
  const Vec3f s = g.gridFromWorld(onSample);
  uint8_t best = 0;
  Vec3i bestAt(-1, -1, -1);
  for (int k = 0; k < g.dims.z(); ++k)
    for (int j = 0; j < g.dims.y(); ++j)
      for (int i = 0; i < g.dims.x(); ++i)
        if ((Vec3f(float(i), float(j), float(k)) - s).norm() < 4 && out[g.linear(i, j, k)] > best)
          best = out[g.linear(i, j, k)], bestAt = Vec3i(i, j, k);
  for (int a = 0; a < 3; ++a) EXPECT_LE(std::fabs(float(bestAt[a]) - s[a]), 0.5f + 1e-3f) << a;  // a nearest voxel
  EXPECT_GT(best, 150);  // within half a voxel per axis of the centre: q <= 3/16
}

TEST(SplatParticles, BallExtentMatchesTheRadius) {
  const ParticleVolumeGrid g = particleGridFor(makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=16")), 40);
  const Vec3f c(20, 15, 18);
  for (float r : {1.5f, 3.0f, 5.5f}) {
    std::vector<uint8_t> out(g.voxelCount());
    splatParticles(particlesAt({g.worldFromGrid(c)}), g, r, out.data());
    double maxLit = 0, minDark = 1e9;
    int lit = 0;
    for (int k = 0; k < g.dims.z(); ++k)
      for (int j = 0; j < g.dims.y(); ++j)
        for (int i = 0; i < g.dims.x(); ++i) {
          const double d = (Vec3f(float(i), float(j), float(k)) - c).norm();
          const uint8_t value = out[g.linear(i, j, k)];
          const double q = d * d / (r * r), expected = q < 1 ? 255 * (1 - q) * (1 - q) : 0;
          EXPECT_NEAR(value, expected, 0.51) << i << " " << j << " " << k;
          if (value > 0) maxLit = std::max(maxLit, d), ++lit;
          else minDark = std::min(minDark, d);
        }
    EXPECT_LT(maxLit, r);          // nothing beyond the rim...
    EXPECT_GT(minDark, 0.9 * r);   // ...and everything well inside it is lit
    EXPECT_NEAR(lit, 4.18879 * r * r * r, 0.35 * 4.18879 * r * r * r);  // ~ the ball's volume
  }
}

TEST(SplatParticles, ParticlesOutsideTheGridAreIgnored) {
  const ParticleVolumeGrid g = particleGridFor(makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=16")), 24);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const float far = 1e30f;
  const std::vector<Vec3f> outside = {g.worldFromGrid(Vec3f(-3.6f, 5, 5)), g.worldFromGrid(Vec3f(5, 27, 5)),
                                      g.worldFromGrid(Vec3f(5, 5, -40)), Vec3f(far, 0, 0), Vec3f(-far, -far, -far),
                                      Vec3f(nan, 0, 0), Vec3f(0, inf, 0)};
  std::vector<uint8_t> out(g.voxelCount(), 9);
  splatParticles(particlesAt(outside), g, 3.0f, out.data());
  EXPECT_EQ(*std::max_element(out.begin(), out.end()), 0);
  // A ball straddling the edge is clipped: only its inside part, as the reference says.
  const ParticleSet edge = particlesAt({g.worldFromGrid(Vec3f(-1.0f, 5, 5)), g.worldFromGrid(Vec3f(5, 5, 24.5f))});
  splatParticles(edge, g, 3.0f, out.data());
  EXPECT_EQ(out, naiveSplat(edge, g, 3.0f));
  EXPECT_EQ(out[g.linear(0, 5, 5)], 201);  // 255 (1 - 1/9)^2 one voxel from the centre at -1
}

TEST(SplatParticles, ParallelSplatEqualsSerialReferenceOnAnyThreadCount) {
  const ScalarVolume v = anisotropicVolume();
  const ParticleVolumeGrid g = particleGridFor(v, 30);
  ParticleSet ps;
  ps.resize(400);
  const Box3 box = g.textureBox();
  Rng rng(5, 0, 0);
  for (size_t i = 0; i < ps.size(); ++i) {  // some beyond the box on every side
    Vec3f p;
    for (int a = 0; a < 3; ++a) p[a] = box.lo[a] - 0.2f + (box.hi[a] - box.lo[a] + 0.4f) * float(rng.uniformDouble());
    ps.setPosition(i, p);
  }
  const std::vector<uint8_t> reference = naiveSplat(ps, g, 2.5f);
  const int threads = omp_get_max_threads();
  for (int t : {1, 2, 3}) {
    omp_set_num_threads(t);
    std::vector<uint8_t> out(g.voxelCount());
    splatParticles(ps, g, 2.5f, out.data());
    EXPECT_EQ(out, reference) << t << " threads";
  }
  omp_set_num_threads(threads);
}

}  // namespace
}  // namespace kinvis
