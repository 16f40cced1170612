// Splatting surface discs into the atlas (Sec. V-A): a disc covers its surface area whether or
// not it straddles a chart seam, dilation fills only gutters, and splatting in parallel into
// separate images gives the same result as serially.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "kinvis/bake/surface_splat.hpp"
#include "mesh/atlas_test_meshes.hpp"
#include "mesh/test_meshes.hpp"

namespace kinvis {
namespace {

constexpr double kPi = std::numbers::pi;

// Surface area a disc of world radius r covers, weighted by splatWeight: integral of w 2 pi rho.
double expectedCoverage(float r) {
  double sum = 0;
  const int steps = 20000;
  for (int i = 0; i < steps; ++i) {
    const double rho = (i + 0.5) * r / steps;
    sum += splatWeight(float(rho), r) * 2 * kPi * rho * r / steps;
  }
  return sum;
}

struct Scene {
  TriMesh mesh;
  MeshTopology topo;
  SurfaceAtlas atlas;
  std::vector<double> texelArea;  // per face: world area of one of its texels
};

Scene makeScene(TriMesh mesh, int size) {
  Scene s;
  s.mesh = std::move(mesh);
  s.topo = MeshTopology::build(s.mesh);
  AtlasOptions options;
  options.size = size;
  s.atlas = buildAtlas(s.mesh, s.topo, options);
  for (int32_t f = 0; f < s.mesh.faceCount(); ++f) s.texelArea.push_back(s.mesh.faceArea(f) / test::uvArea(s.atlas, f));
  return s;
}

// World area covered: sum of coverage times the world area of each owned texel.
double coveredArea(const Scene& s, const SurfaceSplatter& splatter, const std::vector<float>& image) {
  double sum = 0;
  for (size_t t = 0; t < image.size(); ++t)
    if (const int32_t f = splatter.texelFace()[t]; f >= 0) sum += image[t] * s.texelArea[f];
  return sum;
}

TEST(SplatWeight, FullInsideSoftEdgeZeroOutside) {
  EXPECT_FLOAT_EQ(splatWeight(0.f, 1.f), 1.f);
  EXPECT_FLOAT_EQ(splatWeight(0.6f, 1.f), 1.f);
  EXPECT_NEAR(splatWeight(0.8f, 1.f), 0.5f, 1e-6);
  EXPECT_FLOAT_EQ(splatWeight(1.f, 1.f), 0.f);
  EXPECT_FLOAT_EQ(splatWeight(2.f, 1.f), 0.f);
  EXPECT_NEAR(expectedCoverage(1.f), 0.648 * kPi, 1e-4);  // the documented integral
}

TEST(SurfaceSplat, DiscInsideAChartCoversItsArea) {
  const Scene s = makeScene(test::make("builtin:plane?n=16"), 512);
  ASSERT_EQ(s.atlas.chartCount, 1);
  const SurfaceSplatter splatter(s.mesh, s.topo, s.atlas);
  std::vector<float> image(size_t(512) * 512, 0.f);
  const float r = 0.15f;
  splatter.splat(s.mesh.faceCount() / 2 + 7, 0.3f, 0.3f, r, image.data());
  EXPECT_NEAR(coveredArea(s, splatter, image) / expectedCoverage(r), 1.0, 0.03);
  EXPECT_LE(*std::max_element(image.begin(), image.end()), 1.f);
  EXPECT_GE(*std::min_element(image.begin(), image.end()), 0.f);
}

// On a sphere of radius 1, the points within chord distance d of a surface point cover pi d^2.
TEST(SurfaceSplat, DiscStraddlingAChartSeamCoversTheSameAreaInBothCharts) {
  const Scene s = makeScene(test::makeSphere(1.0, 160, 80), 1024);
  ASSERT_GT(s.atlas.chartCount, 1);
  const SurfaceSplatter splatter(s.mesh, s.topo, s.atlas);
  const float r = 0.08f;
  // A seam edge far from the poles: centre the disc on its midpoint.
  int32_t face = -1, edge = -1;
  for (int32_t f = 0; f < s.mesh.faceCount() && face < 0; ++f)
    for (int e = 0; e < 3; ++e) {
      const int32_t g = s.topo.across[f][e];
      if (g >= 0 && s.atlas.chartOfFace[g] != s.atlas.chartOfFace[f] &&
          std::abs(s.mesh.positions[s.mesh.triangles[f][e]].z()) < 0.5f) {
        face = f, edge = e;
        break;
      }
    }
  ASSERT_GE(face, 0);
  float w[3] = {0, 0, 0};
  w[edge] = w[(edge + 1) % 3] = 0.5f;
  std::vector<float> seam(size_t(1024) * 1024, 0.f), inside(seam.size(), 0.f);
  splatter.splat(face, w[1], w[2], r, seam.data());
  const double expected = expectedCoverage(r);
  EXPECT_NEAR(coveredArea(s, splatter, seam) / expected, 1.0, 0.05);
  const int32_t c0 = s.atlas.chartOfFace[face], c1 = s.atlas.chartOfFace[s.topo.across[face][edge]];
  int64_t in0 = 0, in1 = 0;
  for (size_t t = 0; t < seam.size(); ++t)
    if (seam[t] > 0 && splatter.texelFace()[t] >= 0) {
      in0 += s.atlas.chartOfFace[splatter.texelFace()[t]] == c0;
      in1 += s.atlas.chartOfFace[splatter.texelFace()[t]] == c1;
    }
  EXPECT_GT(in0, 20);
  EXPECT_GT(in1, 20);
  // The same disc at the centre of a face deep inside a chart covers the same area.
  splatter.splat(s.mesh.faceCount() / 3, 1 / 3.f, 1 / 3.f, r, inside.data());
  EXPECT_NEAR(coveredArea(s, splatter, inside) / expected, 1.0, 0.05);
}

TEST(SurfaceSplat, DilationFillsGuttersAndNeverTouchesChartTexels) {
  const Scene s = makeScene(test::make("builtin:torus?n=48"), 512);
  const SurfaceSplatter splatter(s.mesh, s.topo, s.atlas);
  const int n = splatter.size();
  const auto& owner = splatter.texelFace();
  std::vector<float> image(size_t(n) * n, 0.f);
  const int32_t chart = s.atlas.chartCount / 2;
  for (size_t t = 0; t < image.size(); ++t)
    if (owner[t] >= 0 && s.atlas.chartOfFace[owner[t]] == chart) image[t] = 1.f;
  const std::vector<float> before = image;
  splatter.dilate(image.data());
  EXPECT_GT(splatter.gutterTexelCount(), size_t(0));
  int64_t edgeGutter = 0, filled = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const size_t t = size_t(j) * n + i;
      if (owner[t] >= 0) {
        EXPECT_EQ(image[t], before[t]) << "dilation wrote into a chart texel";
        continue;
      }
      bool nextToChart = false;
      for (auto [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= n || b >= n) continue;
        const int32_t f = owner[size_t(b) * n + a];
        nextToChart = nextToChart || (f >= 0 && s.atlas.chartOfFace[f] == chart);
      }
      if (nextToChart) {
        ++edgeGutter;
        filled += image[t] == 1.f;
      }
    }
  EXPECT_GT(edgeGutter, 0);
  EXPECT_EQ(filled, edgeGutter);
}

TEST(SurfaceSplat, ParallelSplatsIntoSeparateImagesMatchSerial) {
  const Scene s = makeScene(test::make("builtin:sphere?n=12"), 256);
  const SurfaceSplatter splatter(s.mesh, s.topo, s.atlas);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int32_t> anyFace(0, s.mesh.faceCount() - 1);
  std::uniform_real_distribution<float> uni(0, 1);
  struct P { int32_t f; float u, v; };
  std::vector<P> particles(4000);
  for (P& p : particles) {
    p = {anyFace(rng), uni(rng), uni(rng)};
    if (p.u + p.v > 1) p.u = 1 - p.u, p.v = 1 - p.v;
  }
  const size_t texels = size_t(256) * 256;
  std::vector<float> serial(texels, 0.f);
  for (const P& p : particles) splatter.splat(p.f, p.u, p.v, 0.04f, serial.data());
  std::vector<std::vector<float>> part(4, std::vector<float>(texels, 0.f));
#pragma omp parallel for schedule(static)
  for (int k = 0; k < 4; ++k)
    for (size_t i = k; i < particles.size(); i += 4) splatter.splat(particles[i].f, particles[i].u, particles[i].v, 0.04f, part[k].data());
  for (size_t t = 0; t < texels; ++t)
    EXPECT_EQ(serial[t], std::max({part[0][t], part[1][t], part[2][t], part[3][t]})) << "texel " << t;
}

// Its time is bench/atlas_bench.cpp's (BM_SurfaceSplat100k); here only what one frame makes.
TEST(SurfaceSplat, HundredThousandParticlesCoverTheAtlasAt2048) {
  const TriMesh mesh = test::make("builtin:sphere");
  const MeshTopology topo = MeshTopology::build(mesh);
  const SurfaceAtlas atlas = buildAtlas(mesh, topo, AtlasOptions{});
  const SurfaceSplatter splatter(mesh, topo, atlas);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int32_t> anyFace(0, mesh.faceCount() - 1);
  std::uniform_real_distribution<float> uni(0, 1);
  std::vector<float> image(size_t(atlas.size) * atlas.size, 0.f);
  const int count = 100000;
  const float r = 0.01f;  // about 4 texels at this density
  for (int i = 0; i < count; ++i) {
    float u = uni(rng), v = uni(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    splatter.splat(anyFace(rng), u, v, r, image.data());
  }
  splatter.dilate(image.data());
  // 1e5 discs of ~50 texels on ~2.6e6 chart texels: a good part of the atlas is covered, every
  // value is a coverage in [0, 1].
  size_t covered = 0;
  for (float c : image) {
    ASSERT_TRUE(c >= 0.f && c <= 1.f) << c;
    covered += c > 0.f;
  }
  EXPECT_GT(double(covered), 0.2 * atlas.fill * double(image.size()));
}

}  // namespace
}  // namespace kinvis
