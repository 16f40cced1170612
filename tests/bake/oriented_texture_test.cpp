// Oriented texture (Sec. VIII): the strokes of the LIC and hatch textures run along the chosen
// principal direction field, the two fields give perpendicular strokes, flat regions stay grey and
// gutters copy their chart's edge.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kinvis/bake/oriented_texture.hpp"
#include "kinvis/bake/surface_splat.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "mesh/atlas_test_meshes.hpp"

namespace kinvis {
namespace {

// Stroke direction at texel (i, j) from the structure tensor of the image over a window of
// radius w (gradients by central differences inside one chart); the stroke runs along the
// eigenvector of the smaller eigenvalue. Returns false where too few gradients are available or
// their energy per texel is below minEnergy.
bool strokeDirection(const std::vector<uint8_t>& image, const std::vector<int32_t>& chart, int n, int i, int j,
                     int w, Vec2d& out, double minEnergy = 0) {
  double sxx = 0, sxy = 0, syy = 0;
  int used = 0;
  const int32_t c = chart[size_t(j) * n + i];
  auto at = [&](int x, int y) { return double(image[size_t(y) * n + x]); };
  auto same = [&](int x, int y) { return x >= 0 && y >= 0 && x < n && y < n && chart[size_t(y) * n + x] == c; };
  for (int y = j - w; y <= j + w; ++y)
    for (int x = i - w; x <= i + w; ++x) {
      if (!same(x, y) || !same(x - 1, y) || !same(x + 1, y) || !same(x, y - 1) || !same(x, y + 1)) continue;
      const double gx = 0.5 * (at(x + 1, y) - at(x - 1, y)), gy = 0.5 * (at(x, y + 1) - at(x, y - 1));
      sxx += gx * gx, sxy += gx * gy, syy += gy * gy;
      ++used;
    }
  if (used < (2 * w + 1) * (2 * w + 1) / 2 || (sxx + syy) / used < minEnergy) return false;
  // Major eigenvector (gradient direction) at angle 0.5 atan2(2 sxy, sxx - syy); strokes across it.
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy) + std::numbers::pi / 2;
  out = Vec2d(std::cos(theta), std::sin(theta));
  return true;
}

// Angle between two line directions, degrees in [0, 90].
double lineAngle(const Vec2d& a, const Vec2d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / std::numbers::pi;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct TorusTexture {
  TriMesh mesh = test::make("builtin:torus?n=96");
  SurfaceAtlas atlas;
  AtlasTexels texels;
  VertexCurvature curvature;
  std::vector<int32_t> chart;
  TorusTexture() {
    AtlasOptions options;
    options.size = 1024;
    atlas = test::atlasOf(mesh, options);
    texels = rasterizeAtlas(mesh, atlas);
    curvature = computeCurvature(mesh);
    for (int32_t f : texels.face) chart.push_back(f < 0 ? -1 : atlas.chartOfFace[f]);
  }
};

TEST(OrientedTexture, StrokesFollowTheChosenFieldAndTheTwoFieldsArePerpendicular) {
  const TorusTexture s;
  const int n = s.atlas.size;
  OrientedTextureOptions o1, o2;
  o2.field = 2;
  const std::vector<uint8_t> t1 = makeOrientedTexture(s.mesh, s.atlas, s.curvature, o1);
  const std::vector<uint8_t> t2 = makeOrientedTexture(s.mesh, s.atlas, s.curvature, o2);
  const AtlasDirections d1 = atlasDirections(s.mesh, s.atlas, s.texels, s.curvature, 1);
  const AtlasDirections d2 = atlasDirections(s.mesh, s.atlas, s.texels, s.curvature, 2);
  std::vector<double> err1, err2, between, exact1;
  // The exact first direction of the torus (R = 1, r = 0.4) at a texel, mapped into texel space
  // through its face's corners (independent of atlasDirections).
  auto exactDirection = [&](size_t t) {
    const int32_t f = s.texels.face[t];
    const auto& tri = s.mesh.triangles[f];
    Eigen::Matrix<double, 3, 2> e;
    e << (s.mesh.positions[tri[1]] - s.mesh.positions[tri[0]]).cast<double>(),
        (s.mesh.positions[tri[2]] - s.mesh.positions[tri[0]]).cast<double>();
    Eigen::Matrix2d uv;
    uv << (s.atlas.uv[f][1] - s.atlas.uv[f][0]).cast<double>(), (s.atlas.uv[f][2] - s.atlas.uv[f][0]).cast<double>();
    const Vec3d d = torusCurvatureAt(s.texels.point[t].cast<double>(), 1.0, 0.4).dir1;
    return Vec2d(uv * (e.transpose() * e).inverse() * e.transpose() * d);
  };
  for (int j = 4; j < n - 4; j += 9)
    for (int i = 4; i < n - 4; i += 9) {
      const size_t t = size_t(j) * n + i;
      if (s.chart[t] < 0 || d1.anisotropy[t] < 0.4f) continue;
      Vec2d a, b;
      if (!strokeDirection(t1, s.chart, n, i, j, 4, a) || !strokeDirection(t2, s.chart, n, i, j, 4, b)) continue;
      err1.push_back(lineAngle(a, d1.direction[t].cast<double>()));
      err2.push_back(lineAngle(b, d2.direction[t].cast<double>()));
      between.push_back(lineAngle(a, b));
      exact1.push_back(lineAngle(a, exactDirection(t)));
    }
  ASSERT_GT(err1.size(), 500u);
  std::printf("stroke direction error: d1 median %.1f deg (exact torus d1: %.1f), d2 median %.1f deg; d1-d2 "
              "strokes median %.1f deg (%zu samples)\n", median(err1), median(exact1), median(err2), median(between),
              err1.size());
  EXPECT_LT(median(exact1), 12.0);
  EXPECT_LT(median(err1), 12.0);
  EXPECT_LT(median(err2), 12.0);
  EXPECT_GT(median(between), 70.0);
}

TEST(OrientedTexture, HatchStrokesFollowTheChosenFieldAndFadeWhereItIsUndefined) {
  const TorusTexture s;
  const int n = s.atlas.size;
  OrientedTextureOptions o1, o2;
  o1.style = o2.style = OrientedTextureStyle::Hatch;
  o1.density = o2.density = 0.3f;
  o2.field = 2;
  const std::vector<uint8_t> t1 = makeOrientedTexture(s.mesh, s.atlas, s.curvature, o1);
  const std::vector<uint8_t> t2 = makeOrientedTexture(s.mesh, s.atlas, s.curvature, o2);
  const AtlasDirections d1 = atlasDirections(s.mesh, s.atlas, s.texels, s.curvature, 1);
  const AtlasDirections d2 = atlasDirections(s.mesh, s.atlas, s.texels, s.curvature, 2);
  std::vector<double> err1, err2;
  int dark = 0, owned = 0;
  for (size_t t = 0; t < t1.size(); ++t)
    if (s.chart[t] >= 0) ++owned, dark += t1[t] < 100;
  // Strokes cover about `density` of the surface (less where they overlap or end at charts).
  const double covered = double(dark) / owned;
  for (int j = 8; j < n - 8; j += 9)
    for (int i = 8; i < n - 8; i += 9) {
      const size_t t = size_t(j) * n + i;
      if (s.chart[t] < 0 || d1.anisotropy[t] < 0.4f) continue;
      Vec2d a, b;
      if (strokeDirection(t1, s.chart, n, i, j, 8, a, 100)) err1.push_back(lineAngle(a, d1.direction[t].cast<double>()));
      if (strokeDirection(t2, s.chart, n, i, j, 8, b, 100)) err2.push_back(lineAngle(b, d2.direction[t].cast<double>()));
    }
  ASSERT_GT(err1.size(), 300u);
  ASSERT_GT(err2.size(), 300u);
  std::printf("hatch: %.2f of the surface dark; stroke direction error d1 median %.1f deg, d2 %.1f deg (%zu, %zu)\n",
              covered, median(err1), median(err2), err1.size(), err2.size());
  EXPECT_GT(covered, 0.1);
  EXPECT_LT(covered, 0.4);
  EXPECT_LT(median(err1), 12.0);
  EXPECT_LT(median(err2), 12.0);

  const TriMesh plane = test::make("builtin:plane?n=16");
  AtlasOptions options;
  options.size = 128;
  const SurfaceAtlas atlas = test::atlasOf(plane, options);
  const std::vector<uint8_t> flat = makeOrientedTexture(plane, atlas, computeCurvature(plane), o1);
  EXPECT_TRUE(std::all_of(flat.begin(), flat.end(), [](uint8_t v) { return v == 128; }));
}

TEST(OrientedTexture, ContrastFadesWhereTheFieldIsUnreliable) {
  // The distorted sphere has umbilic regions: below minAnisotropy texels are neutral grey, in the
  // fade band contrast is reduced, above twice it full (Sec. VIII: no noise where d1 is undefined).
  const TriMesh mesh = test::make("builtin:sphere?n=16");
  AtlasOptions options;
  options.size = 512;
  const SurfaceAtlas atlas = test::atlasOf(mesh, options);
  const AtlasTexels texels = rasterizeAtlas(mesh, atlas);
  const VertexCurvature curvature = computeCurvature(mesh);
  const AtlasDirections d = atlasDirections(mesh, atlas, texels, curvature, 1);
  for (const OrientedTextureStyle style : {OrientedTextureStyle::Lic, OrientedTextureStyle::Hatch}) {
    OrientedTextureOptions o;
    o.style = style;
    o.density = 0.3f;
    const std::vector<uint8_t> t = makeOrientedTexture(mesh, atlas, curvature, o);
    double contrast[3] = {0, 0, 0};
    int64_t count[3] = {0, 0, 0};
    for (size_t k = 0; k < t.size(); ++k) {
      if (texels.face[k] < 0) continue;
      const int bin = d.anisotropy[k] < o.minAnisotropy ? 0 : d.anisotropy[k] < 2 * o.minAnisotropy ? 1 : 2;
      contrast[bin] += std::abs(double(t[k]) - 128), ++count[bin];
    }
    for (int b = 0; b < 3; ++b) contrast[b] /= std::max<int64_t>(1, count[b]);
    std::printf("%s contrast by anisotropy: < 0.15: %.2f (%ld texels), 0.15-0.3: %.1f (%ld), > 0.3: %.1f (%ld)\n",
                style == OrientedTextureStyle::Lic ? "lic" : "hatch", contrast[0], long(count[0]), contrast[1],
                long(count[1]), contrast[2], long(count[2]));
    ASSERT_GT(count[0], 1000);
    ASSERT_GT(count[1], 1000);
    ASSERT_GT(count[2], 1000);
    EXPECT_LT(contrast[0], 0.5);  // at most rounding
    EXPECT_LT(contrast[1], 0.8 * contrast[2]);
    EXPECT_GT(contrast[2], 10.0);
  }
}

TEST(OrientedTexture, FlatSurfacesAndGuttersAreGreyAndTheNoiseIsSeeded) {
  const TriMesh plane = test::make("builtin:plane?n=16");
  AtlasOptions options;
  options.size = 128;
  const SurfaceAtlas atlas = test::atlasOf(plane, options);
  const VertexCurvature curvature = computeCurvature(plane);
  const std::vector<uint8_t> flat = makeOrientedTexture(plane, atlas, curvature);
  EXPECT_TRUE(std::all_of(flat.begin(), flat.end(), [](uint8_t v) { return v == 128; }));

  const TorusTexture s;
  OrientedTextureOptions a, b;
  b.seed = 2;
  const std::vector<uint8_t> ta = makeOrientedTexture(s.mesh, s.atlas, s.curvature, a);
  EXPECT_EQ(ta, makeOrientedTexture(s.mesh, s.atlas, s.curvature, a));
  EXPECT_NE(ta, makeOrientedTexture(s.mesh, s.atlas, s.curvature, b));
  double spread = 0;
  int64_t owned = 0;
  // Gutter texels copy their nearest chart texel (so filtering never brings grey into a seam);
  // texels beyond the gutter stay grey.
  std::vector<uint8_t> dilated(ta.size(), 0);
  for (const auto& [to, from] : gutterSources(s.texels.face, s.atlas.size, s.atlas.gutter)) {
    EXPECT_EQ(ta[to], ta[from]) << "gutter texel " << to;
    dilated[to] = 1;
  }
  int64_t gutterDark = 0, gutterCount = 0, ownedNotGrey = 0;
  for (size_t t = 0; t < ta.size(); ++t) {
    if (s.chart[t] < 0) {
      if (!dilated[t]) {
        EXPECT_EQ(ta[t], 128) << "empty texel " << t;
      }
      gutterDark += dilated[t] && ta[t] != 128, gutterCount += dilated[t];
      continue;
    }
    spread += std::abs(double(ta[t]) - 128);
    ownedNotGrey += ta[t] != 128;
    ++owned;
  }
  EXPECT_GT(spread / double(owned), 15.0);  // strokes have contrast where the field is defined
  EXPECT_GT(gutterCount, 1000);
  // Gutters are about as often non-grey as the charts (0 before dilation).
  std::printf("non-grey texels: %.3f of the gutters, %.3f of the charts\n", double(gutterDark) / double(gutterCount),
              double(ownedNotGrey) / double(owned));
  EXPECT_GT(double(gutterDark) / double(gutterCount), 0.8 * double(ownedNotGrey) / double(owned));
  OrientedTextureOptions bad;
  bad.field = 3;
  EXPECT_THROW(makeOrientedTexture(s.mesh, s.atlas, s.curvature, bad), InputError);
}

}  // namespace
}  // namespace kinvis
