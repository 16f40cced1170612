// Surface atlas (Sec. V-A): charts do not overlap and keep their gutters, every triangle has
// texels, charts are connected and within their normal cone, texel density is uniform, the fill is
// reported, results are deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/mesh/atlas.hpp"
#include "mesh/atlas_test_meshes.hpp"

namespace kinvis {
namespace {

using test::atlasOf;
using test::make;
using test::uvArea;

// Texel centres strictly inside each face's UV triangle, at `super` samples per texel side:
// a sample claimed by two faces means overlapping UVs.
int64_t overlappingSamples(const SurfaceAtlas& atlas, int super) {
  const int n = atlas.size * super;
  std::vector<int32_t> owner(size_t(n) * n, -1);
  int64_t overlaps = 0;
  for (size_t f = 0; f < atlas.uv.size(); ++f) {
    const Vec2f a = atlas.uv[f][0] * float(super), b = atlas.uv[f][1] * float(super), c = atlas.uv[f][2] * float(super);
    const double area2 = double(b.x() - a.x()) * (c.y() - a.y()) - double(b.y() - a.y()) * (c.x() - a.x());
    if (area2 == 0) continue;
    const int i0 = std::max(0, int(std::min({a.x(), b.x(), c.x()})) - 1);
    const int i1 = std::min(n - 1, int(std::max({a.x(), b.x(), c.x()})) + 1);
    const int j0 = std::max(0, int(std::min({a.y(), b.y(), c.y()})) - 1);
    const int j1 = std::min(n - 1, int(std::max({a.y(), b.y(), c.y()})) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double px = i + 0.5, py = j + 0.5;
        const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area2;
        const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area2;
        const double w2 = 1 - w0 - w1;
        if (w0 <= 1e-4 || w1 <= 1e-4 || w2 <= 1e-4) continue;
        int32_t& o = owner[size_t(j) * n + i];
        if (o >= 0) ++overlaps;
        o = int32_t(f);
      }
  }
  return overlaps;
}

// Every chart's texel box, grown by the gutter, holds no texel of another chart's box.
int64_t gutterViolations(const SurfaceAtlas& atlas) {
  const int n = atlas.size, g = atlas.gutter;
  std::vector<std::array<int, 4>> box(atlas.chartCount, {n, n, -1, -1});
  for (size_t f = 0; f < atlas.uv.size(); ++f)
    for (const Vec2f& p : atlas.uv[f]) {
      auto& b = box[atlas.chartOfFace[f]];
      b[0] = std::min(b[0], int(std::floor(p.x()))), b[1] = std::min(b[1], int(std::floor(p.y())));
      b[2] = std::max(b[2], int(std::floor(p.x()))), b[3] = std::max(b[3], int(std::floor(p.y())));
    }
  std::vector<int32_t> core(size_t(n) * n, -1);
  int64_t violations = 0;
  for (int32_t c = 0; c < atlas.chartCount; ++c)
    for (int j = box[c][1]; j <= std::min(n - 1, box[c][3]); ++j)
      for (int i = box[c][0]; i <= std::min(n - 1, box[c][2]); ++i) {
        int32_t& o = core[size_t(j) * n + i];
        if (o >= 0 && o != c) ++violations;
        o = c;
      }
  for (int32_t c = 0; c < atlas.chartCount; ++c) {
    if (box[c][0] - g < 0 || box[c][1] - g < 0 || box[c][2] + g >= n || box[c][3] + g >= n) ++violations;
    for (int j = std::max(0, box[c][1] - g); j <= std::min(n - 1, box[c][3] + g); ++j)
      for (int i = std::max(0, box[c][0] - g); i <= std::min(n - 1, box[c][2] + g); ++i) {
        const int32_t o = core[size_t(j) * n + i];
        if (o >= 0 && o != c) ++violations;
      }
  }
  return violations;
}

class AtlasBuiltin : public ::testing::TestWithParam<const char*> {};

TEST_P(AtlasBuiltin, ChartsDoNotOverlapAndKeepTheirGutters) {
  const TriMesh mesh = make(GetParam());
  AtlasOptions options;
  options.size = 1024;
  const SurfaceAtlas atlas = atlasOf(mesh, options);
  EXPECT_FALSE(atlas.fromFile);
  EXPECT_EQ(atlas.gutter, options.gutter);
  ASSERT_EQ(atlas.uv.size(), size_t(mesh.faceCount()));
  for (size_t f = 0; f < atlas.uv.size(); ++f) {
    for (const Vec2f& p : atlas.uv[f]) {
      EXPECT_GE(p.minCoeff(), 0.f);
      EXPECT_LE(p.maxCoeff(), float(atlas.size));
    }
    EXPECT_GT(uvArea(atlas, int32_t(f)), 0.0) << "face " << f << " is flipped or flat in the atlas";
  }
  EXPECT_EQ(overlappingSamples(atlas, 4), 0);
  EXPECT_EQ(gutterViolations(atlas), 0);
}

TEST_P(AtlasBuiltin, EveryTriangleOwnsTexels) {
  const TriMesh mesh = make(GetParam());
  AtlasOptions options;
  options.size = 1024;
  const SurfaceAtlas atlas = atlasOf(mesh, options);
  const AtlasTexels texels = rasterizeAtlas(mesh, atlas);
  EXPECT_EQ(texels.facesWithoutTexels, 0);
  std::vector<int32_t> count(mesh.faceCount(), 0);
  for (int32_t f : texels.face)
    if (f >= 0) ++count[f];
  EXPECT_GE(*std::min_element(count.begin(), count.end()), 1);
  // Each owned texel's surface point lies on its face (inside its bounding box, with slack).
  for (size_t t = 0; t < texels.face.size(); t += 97) {
    const int32_t f = texels.face[t];
    if (f < 0) continue;
    Box3 box;
    for (int32_t v : mesh.triangles[f]) box.extend(mesh.positions[v]);
    EXPECT_TRUE(((texels.point[t] - box.lo).array() >= -1e-5f).all() && ((box.hi - texels.point[t]).array() >= -1e-5f).all());
  }
}

TEST_P(AtlasBuiltin, ChartsAreConnectedAndWithinTheirNormalCone) {
  const TriMesh mesh = make(GetParam());
  const MeshTopology topo = MeshTopology::build(mesh);
  AtlasOptions options;
  options.size = 1024;
  const SurfaceAtlas atlas = buildAtlas(mesh, topo, options);
  std::vector<Vec3d> normalSum(atlas.chartCount, Vec3d::Zero());
  std::vector<int32_t> firstFace(atlas.chartCount, -1), faces(atlas.chartCount, 0);
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    const int32_t c = atlas.chartOfFace[f];
    ASSERT_GE(c, 0);
    ASSERT_LT(c, atlas.chartCount);
    normalSum[c] += double(mesh.faceArea(f)) * mesh.faceNormal(f).cast<double>();
    if (firstFace[c] < 0) firstFace[c] = f;
    ++faces[c];
  }
  const double cosMax = std::cos(options.maxChartAngleDeg * std::numbers::pi / 180);
  for (int32_t f = 0; f < mesh.faceCount(); ++f)
    if (faces[atlas.chartOfFace[f]] > 1) {
      EXPECT_GE(mesh.faceNormal(f).cast<double>().dot(normalSum[atlas.chartOfFace[f]].normalized()), cosMax - 1e-6);
    }
  // Flood fill inside each chart from its first face reaches all of its faces.
  std::vector<uint8_t> seen(mesh.faceCount(), 0);
  for (int32_t c = 0; c < atlas.chartCount; ++c) {
    ASSERT_GE(firstFace[c], 0) << "chart " << c << " has no faces";
    std::vector<int32_t> stack{firstFace[c]};
    seen[firstFace[c]] = 1;
    int32_t reached = 0;
    while (!stack.empty()) {
      const int32_t f = stack.back();
      stack.pop_back();
      ++reached;
      for (int32_t g : topo.across[f])
        if (g >= 0 && !seen[g] && atlas.chartOfFace[g] == c) seen[g] = 1, stack.push_back(g);
    }
    EXPECT_EQ(reached, faces[c]) << "chart " << c << " is not one connected patch";
  }
}

TEST_P(AtlasBuiltin, TexelDensityIsUniformAndFillIsReported) {
  const TriMesh mesh = make(GetParam());
  AtlasOptions options;
  options.size = 1024;
  const SurfaceAtlas atlas = atlasOf(mesh, options);
  double uvTotal = 0, lo = 1e30, hi = 0;
  const double density2 = atlas.texelsPerWorld * atlas.texelsPerWorld;
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    const double ratio = uvArea(atlas, f) / (mesh.faceArea(f) * density2);
    lo = std::min(lo, ratio), hi = std::max(hi, ratio);
    uvTotal += uvArea(atlas, f);
  }
  // Projection onto a chart plane within a 50-degree cone: cos(50 deg) = 0.64 between faces of a
  // chart; normalised per chart, so every face is within [0.64, 1.56] of the mean density.
  EXPECT_GE(lo, 0.6);
  EXPECT_LE(hi, 1.6);
  EXPECT_NEAR(uvTotal / (mesh.area() * density2), 1.0, 1e-3);
  EXPECT_GT(atlas.fill, 0.4);
  const AtlasTexels texels = rasterizeAtlas(mesh, atlas);
  const double owned = double(std::count_if(texels.face.begin(), texels.face.end(), [](int32_t f) { return f >= 0; }));
  EXPECT_NEAR(atlas.fill, owned / double(texels.face.size()), 0.01);
  RecordProperty("fill", std::to_string(atlas.fill));
  RecordProperty("density_band", std::to_string(lo) + ".." + std::to_string(hi));
  std::printf("%s: %d charts, fill %.3f, density ratio %.3f..%.3f, %.1f texels/unit\n", GetParam(),
              atlas.chartCount, atlas.fill, lo, hi, atlas.texelsPerWorld);
}

TEST_P(AtlasBuiltin, IsDeterministic) {
  const TriMesh mesh = make(GetParam());
  AtlasOptions options;
  options.size = 512;
  const SurfaceAtlas a = atlasOf(mesh, options), b = atlasOf(mesh, options);
  EXPECT_EQ(a.chartOfFace, b.chartOfFace);
  ASSERT_EQ(a.uv.size(), b.uv.size());
  for (size_t f = 0; f < a.uv.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.uv[f][k], b.uv[f][k]);
  EXPECT_EQ(a.texelsPerWorld, b.texelsPerWorld);
}

INSTANTIATE_TEST_SUITE_P(AtlasShapes, AtlasBuiltin,
                         ::testing::Values("builtin:sphere", "builtin:torus", "builtin:heightfield?n=64",
                                           "builtin:cylinder", "builtin:sheets"));

TEST(AtlasTiny, ATriangleSmallerThanATexelStillGetsOne) {
  const TriMesh mesh = test::squareAroundTinyTriangle(1e-3f);
  AtlasOptions options;
  options.size = 64;
  options.gutter = 2;
  const SurfaceAtlas atlas = atlasOf(mesh, options);
  EXPECT_LT(uvArea(atlas, 0), 0.01);  // the tiny face is far below one texel
  const AtlasTexels texels = rasterizeAtlas(mesh, atlas);
  EXPECT_EQ(texels.facesWithoutTexels, 0);
  std::vector<int32_t> count(mesh.faceCount(), 0);
  for (int32_t f : texels.face)
    if (f >= 0) ++count[f];
  for (int32_t f = 0; f < mesh.faceCount(); ++f) EXPECT_GE(count[f], 1) << "face " << f;
}

TEST(AtlasCone, ANarrowerConeGivesMoreCharts) {
  const TriMesh mesh = make("builtin:sphere");
  AtlasOptions wide, narrow;
  wide.size = narrow.size = 512;
  narrow.maxChartAngleDeg = 20;
  EXPECT_GT(atlasOf(mesh, narrow).chartCount, 2 * atlasOf(mesh, wide).chartCount);
}

TEST(AtlasOptionsCheck, BadOptionsAreInputErrors) {
  const TriMesh mesh = make("builtin:plane?n=4");
  AtlasOptions small;
  small.size = 8;
  EXPECT_THROW(atlasOf(mesh, small), InputError);
  AtlasOptions gutter;
  gutter.gutter = -1;
  EXPECT_THROW(atlasOf(mesh, gutter), InputError);
}

// Its time is bench/atlas_bench.cpp's (BM_Atlas200kTriangles); here only what it builds.
TEST(AtlasLarge, TwoHundredThousandTrianglesGiveAFullAtlas) {
  const TriMesh mesh = make("builtin:sphere?n=100");
  ASSERT_GE(mesh.faceCount(), 200000);
  const MeshTopology topo = MeshTopology::build(mesh);
  const SurfaceAtlas atlas = buildAtlas(mesh, topo, AtlasOptions{});
  EXPECT_GT(atlas.fill, 0.4);
  EXPECT_GE(atlas.chartCount, 1);
  ASSERT_EQ(atlas.uv.size(), size_t(mesh.faceCount()));
  // Every corner inside the texture.
  for (const auto& face : atlas.uv)
    for (const auto& c : face) {
      ASSERT_TRUE(c.allFinite());
      ASSERT_GE(c.minCoeff(), 0.f);
      ASSERT_LE(c.maxCoeff(), float(atlas.size));
    }
}

}  // namespace
}  // namespace kinvis
