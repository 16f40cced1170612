// Triangles turned to face as their neighbours do (an STL soup's facets often face either way):
// afterwards every edge two triangles share runs opposite ways in them, the orientation most of
// a component had is kept, and a surface no orientation fits is left as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "kinvis/mesh/curvature.hpp"
#include "kinvis/mesh/topology.hpp"
#include "mesh/test_meshes.hpp"

namespace kinvis {
namespace {

// Edges used twice the same way: 0 on a consistently oriented surface.
int sameWayEdges(const TriMesh& mesh) {
  std::map<std::pair<int32_t, int32_t>, int> directed;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) ++directed[{t[size_t(e)], t[size_t((e + 1) % 3)]}];
  int same = 0;
  for (const auto& [edge, count] : directed) same += count > 1;
  return same;
}

double signedVolume(const TriMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles)
    v += double(mesh.positions[size_t(t[0])].dot(mesh.positions[size_t(t[1])].cross(mesh.positions[size_t(t[2])]))) / 6;
  return v;
}

TEST(Orientation, FacetsFacingTheOtherWayAreTurnedToAgree) {
  const TriMesh sphere = test::makeSphere(1.0, 24, 12);
  ASSERT_EQ(sameWayEdges(sphere), 0);
  TriMesh soup = sphere;
  int turned = 0;
  for (size_t f = 0; f < soup.triangles.size(); f += 3, ++turned) std::swap(soup.triangles[f][1], soup.triangles[f][2]);
  ASSERT_GT(sameWayEdges(soup), 100);
  const OrientReport report = orientCoherently(soup, MeshTopology::build(soup));
  EXPECT_EQ(report.flipped, turned);
  EXPECT_EQ(report.nonOrientable, 0);
  EXPECT_EQ(soup.triangles, sphere.triangles);  // each turned back, the others untouched
  // The curvature of the soup was wrong where the turned facets' normals cancelled; now it is
  // the sphere's.
  const VertexCurvature k = computeCurvature(soup), expected = computeCurvature(sphere);
  for (size_t v = 0; v < k.k1.size(); ++v) ASSERT_EQ(k.k1[v], expected.k1[v]) << v;
}

TEST(Orientation, AConsistentSurfaceKeepsItsOrientationEvenInwards) {
  TriMesh inward = test::makeSphere(1.0, 24, 12);
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  const double volume = signedVolume(inward);
  ASSERT_LT(volume, 0);
  const TriMesh before = inward;
  EXPECT_EQ(orientCoherently(inward, MeshTopology::build(inward)).flipped, 0);
  EXPECT_EQ(inward.triangles, before.triangles);
  // A minority turned the other way is turned back to the majority's (inward) orientation.
  std::swap(inward.triangles[5][1], inward.triangles[5][2]);
  EXPECT_EQ(orientCoherently(inward, MeshTopology::build(inward)).flipped, 1);
  EXPECT_EQ(inward.triangles, before.triangles);
}

TEST(Orientation, AMoebiusStripIsLeftAsItIs) {
  // A strip of 12 quads whose ends join with a half twist: no orientation agrees all round.
  TriMesh strip;
  constexpr int n = 12;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, twist = a / 2;
    for (const double s : {-0.3, 0.3})
      strip.positions.emplace_back(float((1 + s * std::cos(twist)) * std::cos(a)),
                                   float((1 + s * std::cos(twist)) * std::sin(a)), float(s * std::sin(twist)));
  }
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    int c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    strip.triangles.push_back({a, c, b});
    strip.triangles.push_back({b, c, d});
  }
  const TriMesh before = strip;
  const OrientReport report = orientCoherently(strip, MeshTopology::build(strip));
  EXPECT_EQ(report.nonOrientable, 1);
  EXPECT_EQ(report.flipped, 0);
  EXPECT_EQ(strip.triangles, before.triangles);
}

}  // namespace
}  // namespace kinvis
