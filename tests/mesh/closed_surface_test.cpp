// Which meshes bound a solid (so the renderer may cull back faces), and which way each component
// is wound.
#include "kinvis/mesh/closed_surface.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "mesh/test_meshes.hpp"

namespace kinvis {
namespace {

ClosedSurface check(const TriMesh& m) {
  return findClosedSurface(m.positions, m.triangles);
}

TriMesh reversed(TriMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// Each face with its own three vertices, as a mesh split along every edge.
TriMesh unwelded(const TriMesh& m) {
  TriMesh soup;
  for (const auto& t : m.triangles) {
    const int32_t b = soup.vertexCount();
    for (int k = 0; k < 3; ++k) soup.positions.push_back(m.positions[t[k]]);
    soup.triangles.push_back({b, b + 1, b + 2});
  }
  return soup;
}

TriMesh joined(const TriMesh& a, TriMesh b, const Vec3f& offset) {
  TriMesh m = a;
  const int32_t base = m.vertexCount();
  for (const Vec3f& p : b.positions) m.positions.push_back(p + offset);
  for (auto t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

size_t count(const std::vector<uint8_t>& flags) {
  return size_t(std::count(flags.begin(), flags.end(), 1));
}

TEST(ClosedSurface, OutwardSphereIsClosedAndNeedsNoReversal) {
  const ClosedSurface c = check(test::makeSphere(1, 24, 12));
  ASSERT_TRUE(c.closed);
  EXPECT_EQ(count(c.reversed), 0u);
}

TEST(ClosedSurface, InwardSphereIsReportedFaceByFace) {
  const TriMesh m = reversed(test::makeSphere(1, 24, 12));
  const ClosedSurface c = check(m);
  ASSERT_TRUE(c.closed);
  EXPECT_EQ(count(c.reversed), m.triangles.size());
}

TEST(ClosedSurface, EachComponentIsOrientedOnItsOwn) {
  const TriMesh a = test::makeSphere(1, 16, 8);
  const TriMesh m = joined(a, reversed(test::makeSphere(0.5, 12, 6)), Vec3f(3, 0, 0));
  const ClosedSurface c = check(m);
  ASSERT_TRUE(c.closed);
  for (size_t f = 0; f < m.triangles.size(); ++f)
    EXPECT_EQ(c.reversed[f], f < a.triangles.size() ? 0 : 1) << "face " << f;
}

TEST(ClosedSurface, VerticesAreMatchedByPositionAcrossSeams) {
  const ClosedSurface c = check(unwelded(test::makeSphere(1, 24, 12)));
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(count(c.reversed), 0u);
}

TEST(ClosedSurface, AHoleOpensIt) {
  TriMesh m = test::makeSphere(1, 24, 12);
  m.triangles.erase(m.triangles.begin() + 40);
  EXPECT_FALSE(check(m).closed);
  EXPECT_FALSE(check(test::makePlane(5)).closed);
}

TEST(ClosedSurface, InconsistentWindingOrADoubledFaceIsNotClosed) {
  TriMesh flipped = test::makeSphere(1, 24, 12);
  std::swap(flipped.triangles[40][1], flipped.triangles[40][2]);
  EXPECT_FALSE(check(flipped).closed);
  TriMesh doubled = test::makeSphere(1, 24, 12);
  doubled.triangles.push_back(doubled.triangles[40]);
  EXPECT_FALSE(check(doubled).closed);
}

TEST(ClosedSurface, ASheetWithBothSidesEnclosesNothing) {
  // Every edge meets its reverse, but the two sides enclose no volume: a back face can show.
  const TriMesh plane = test::makePlane(5);
  TriMesh sheet = plane;
  for (auto t : reversed(plane).triangles) sheet.triangles.push_back(t);
  EXPECT_FALSE(check(sheet).closed);
}

TEST(ClosedSurface, DegenerateFacesAreIgnored) {
  TriMesh m = test::makeSphere(1, 24, 12);
  const auto t = m.triangles[5];
  m.triangles.push_back({t[0], t[0], t[1]});
  m.positions.push_back(m.positions[t[2]]);  // a duplicate position: the face collapses too
  m.triangles.push_back({t[1], t[2], m.vertexCount() - 1});
  const ClosedSurface c = check(m);
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(count(c.reversed), 0u);
}

TEST(ClosedSurface, EqualPositionClassesFollowFirstOccurrence) {
  std::vector<int32_t> classOf;
  const std::vector<Vec3f> p = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(-0.f, 0, 0), Vec3f(1, 0, 0),
                                Vec3f(2, 0, 0)};
  EXPECT_EQ(equalPositionClasses(p, classOf), 3);
  EXPECT_EQ(classOf, (std::vector<int32_t>{0, 1, 0, 1, 2}));
}

}  // namespace
}  // namespace kinvis
