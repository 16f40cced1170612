// The user-study height field (Sec. VII): the tallest peak and the deepest valley are at least
// twice as high / deep as every other peak / valley, checked on the surface itself.
#include <gtest/gtest.h>

#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/mesh/topology.hpp"

namespace kinvis {
namespace {

// Local extrema of z on an n x n grid of the surface (8-neighbour), skipping the border.
struct Extrema {
  std::vector<std::pair<Vec2f, double>> maxima, minima;
};

Extrema findExtrema(const HeightfieldInfo& info, int n) {
  std::vector<double> z(size_t(n + 1) * (n + 1));
  auto at = [&](int i, int j) -> double& { return z[size_t(j) * (n + 1) + i]; };
  auto xy = [&](int i) { return info.size * (double(i) / n - 0.5); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) at(i, j) = info.heightAt(xy(i), xy(j));
  Extrema e;
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      bool isMax = true, isMin = true;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          if (di || dj) {
            isMax = isMax && at(i, j) > at(i + di, j + dj);
            isMin = isMin && at(i, j) < at(i + di, j + dj);
          }
      const Vec2f p(float(xy(i)), float(xy(j)));
      if (isMax) e.maxima.push_back({p, at(i, j)});
      if (isMin) e.minima.push_back({p, at(i, j)});
    }
  return e;
}

TEST(BuiltinHeightfield, TallestAndDeepestAreTwiceEveryOtherForManySeeds) {
  for (int seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const HeightfieldInfo info = makeHeightfieldInfo(parseBuiltinSpec("builtin:heightfield?seed=" + std::to_string(seed)));
    ASSERT_EQ(info.bumps.size(), 6u);
    const HeightfieldBump& peak = info.bumps[info.tallestPeak()];
    const HeightfieldBump& valley = info.bumps[info.deepestValley()];
    EXPECT_GT(peak.height, 0);
    EXPECT_LT(valley.height, 0);
    const Extrema e = findExtrema(info, 200);
    double top = -1e9, bottom = 1e9;
    Vec2f topAt = Vec2f::Zero(), bottomAt = Vec2f::Zero();
    for (auto& [p, z] : e.maxima)
      if (z > top) top = z, topAt = p;
    for (auto& [p, z] : e.minima)
      if (z < bottom) bottom = z, bottomAt = p;
    // The global extremes sit on the reported centres (within a grid cell or two).
    EXPECT_LT((topAt - peak.center).norm(), 0.03f);
    EXPECT_LT((bottomAt - valley.center).norm(), 0.03f);
    // Every other significant local maximum / minimum is at most half as high / deep.
    int peaks = 0, valleys = 0;
    for (auto& [p, z] : e.maxima)
      if ((p - topAt).norm() > 0.03f && z > 0.01 * top) {
        EXPECT_LE(z, 0.5 * top);
        ++peaks;
      }
    for (auto& [p, z] : e.minima)
      if ((p - bottomAt).norm() > 0.03f && z < 0.01 * bottom) {
        EXPECT_GE(z, 0.5 * bottom);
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
