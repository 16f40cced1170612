// The user-study height field (Sec. VII): the tallest peak and the deepest valley are at least
// twice as high / deep as every other peak / valley, checked on the surface itself.
#include <gtest/gtest.h>

#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/mesh/topology.hpp"

namespace kinvis {
namespace {

TEST(BuiltinHeightfield, TallestAndDeepestAreTwiceEveryOtherForManySeeds) {
  for (int seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const HeightfieldInfo info = makeHeightfieldInfo(parseBuiltinSpec("builtin:heightfield?seed=" + std::to_string(seed)));
    ASSERT_EQ(info.bumps.size(), 6u);
    const HeightfieldBump& peak = info.bumps[info.tallestPeak()];
    const HeightfieldBump& valley = info.bumps[info.deepestValley()];
    EXPECT_GT(peak.height, 0);
    EXPECT_LT(valley.height, 0);
    std::vector<Vec3d> maxima, minima;
    info.localExtrema(200, maxima, minima);
    double top = -1e9, bottom = 1e9;
    Vec2f topAt = Vec2f::Zero(), bottomAt = Vec2f::Zero();
    for (const Vec3d& e : maxima)
      if (e.z() > top) top = e.z(), topAt = Vec2f(float(e.x()), float(e.y()));
    for (const Vec3d& e : minima)
      if (e.z() < bottom) bottom = e.z(), bottomAt = Vec2f(float(e.x()), float(e.y()));
    // The global extremes sit on the reported centres (within a grid cell or two).
    EXPECT_LT((topAt - peak.center).norm(), 0.03f);
    EXPECT_LT((bottomAt - valley.center).norm(), 0.03f);
    // Every other significant local maximum / minimum is at most half as high / deep.
    int peaks = 0, valleys = 0;
    for (const Vec3d& e : maxima)
      if ((Vec2f(float(e.x()), float(e.y())) - topAt).norm() > 0.03f && e.z() > 0.01 * top) {
        EXPECT_LE(e.z(), 0.5 * top);
        ++peaks;
      }
    for (const Vec3d& e : minima)
      if ((Vec2f(float(e.x()), float(e.y())) - bottomAt).norm() > 0.03f && e.z() < 0.01 * bottom) {
        EXPECT_GE(e.z(), 0.5 * bottom);
        ++valleys;
      }
    EXPECT_EQ(peaks, 2);
    EXPECT_EQ(valleys, 2);
  }
}

TEST(BuiltinHeightfield, MeshFollowsTheInfoAndSeedsDiffer) {
  const BuiltinSpec spec = parseBuiltinSpec("builtin:heightfield?seed=5&n=64&peaks=4&valleys=2");
  const HeightfieldInfo info = makeHeightfieldInfo(spec);
  EXPECT_EQ(info.bumps.size(), 6u);
  const TriMesh m = makeBuiltinMesh(spec);
  EXPECT_EQ(m.faceCount(), 2 * 64 * 64);
  EXPECT_EQ(MeshTopology::build(m).boundaryEdges, 4 * 64);
  for (const Vec3f& p : m.positions) ASSERT_NEAR(p.z(), info.heightAt(p.x(), p.y()), 1e-5);
  for (int32_t f = 0; f < m.faceCount(); ++f) ASSERT_GT(m.faceNormal(f).z(), 0.f);
  // Near-flat border, so the square's edge is not a cliff.
  for (const Vec3f& p : m.positions)
    if (std::max(std::abs(p.x()), std::abs(p.y())) > 0.999f) {
      ASSERT_LT(std::abs(p.z()), 0.05f * 0.25f);
    }
  const HeightfieldInfo other = makeHeightfieldInfo(parseBuiltinSpec("builtin:heightfield?seed=6"));
  EXPECT_NE(other.bumps[0].center, makeHeightfieldInfo(parseBuiltinSpec("builtin:heightfield?seed=5")).bumps[0].center);
}

TEST(BuiltinHeightfield, TooManyBumpsIsAnInputError) {
  EXPECT_THROW(makeHeightfieldInfo(parseBuiltinSpec("builtin:heightfield?peaks=17")), InputError);
  EXPECT_THROW(makeHeightfieldInfo(parseBuiltinSpec("builtin:torus")), InputError);
}

}  // namespace
}  // namespace kinvis
