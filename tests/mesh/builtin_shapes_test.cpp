// Builtin meshes: closed where the shape is closed, outward, the right size and area, and
// (torus) exactly on the analytic surface with known curvature.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/mesh/topology.hpp"

namespace kinvis {
namespace {

constexpr double kPi = std::numbers::pi;

TriMesh make(const std::string& spec) { return makeBuiltinMesh(parseBuiltinSpec(spec)); }

Vec3d centroid(const TriMesh& m, int32_t f) {
  const auto& t = m.triangles[f];
  return (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]).cast<double>() / 3.0;
}

// Closed, manifold, one component, with Euler characteristic V - E + F = chi.
void expectClosed(const TriMesh& m, int chi) {
  const MeshTopology topo = MeshTopology::build(m);
  EXPECT_EQ(topo.boundaryEdges, 0);
  EXPECT_EQ(topo.nonManifoldEdges, 0);
  EXPECT_EQ(topo.componentCount, 1);
  ASSERT_EQ(m.faceCount() % 2, 0);
  EXPECT_EQ(m.vertexCount() - 3 * m.faceCount() / 2 + m.faceCount(), chi);
}

TEST(BuiltinSphere, ClosedOutwardAbout16kTriangles) {
  const TriMesh m = make("builtin:sphere");
  EXPECT_GE(m.faceCount(), 15000);
  EXPECT_LE(m.faceCount(), 17000);
  expectClosed(m, 2);
  double maxDev = 0;
  for (const Vec3f& p : m.positions) maxDev = std::max(maxDev, std::abs(double(p.norm()) - 1.0));
  EXPECT_NEAR(maxDev, 0.12, 1e-4);  // bumps scaled to amp=0.12
  for (int32_t f = 0; f < m.faceCount(); ++f)
    ASSERT_GT(m.faceNormal(f).cast<double>().dot(centroid(m, f).normalized()), 0.3) << "face " << f;
}

TEST(BuiltinSphere, SeedChangesTheBumpsAndIsDeterministic) {
  const TriMesh a = make("builtin:sphere?seed=1"), b = make("builtin:sphere?seed=2"),
                a2 = make("builtin:sphere?seed=1");
  ASSERT_EQ(a.vertexCount(), b.vertexCount());
  EXPECT_EQ(a.positions, a2.positions);
  double diff = 0;
  for (int32_t v = 0; v < a.vertexCount(); ++v) diff = std::max(diff, double((a.positions[v] - b.positions[v]).norm()));
  EXPECT_GT(diff, 0.05);
}

TEST(BuiltinSphere, ResolutionAndAmplitude) {
  const TriMesh m = make("builtin:sphere?n=4&amp=0");
  EXPECT_EQ(m.faceCount(), 20 * 16);
  expectClosed(m, 2);
  for (const Vec3f& p : m.positions) EXPECT_NEAR(p.norm(), 1.f, 1e-6);
}

TEST(BuiltinEllipsoid, ClosedOutwardOnTheEllipsoid) {
  const TriMesh m = make("builtin:ellipsoid?a=1.2&b=0.8&c=0.5&n=20");
  EXPECT_EQ(m.faceCount(), 20 * 20 * 20);
  expectClosed(m, 2);
  for (const Vec3f& p : m.positions) {
    const double q = std::pow(p.x() / 1.2, 2) + std::pow(p.y() / 0.8, 2) + std::pow(p.z() / 0.5, 2);
    ASSERT_NEAR(q, 1.0, 1e-5);
  }
  // Outward: each face normal agrees with the ellipsoid's gradient at its centroid.
  for (int32_t f = 0; f < m.faceCount(); ++f) {
    const Vec3d c = centroid(m, f);
    const Vec3d grad(c.x() / 1.44, c.y() / 0.64, c.z() / 0.25);
    ASSERT_GT(m.faceNormal(f).cast<double>().dot(grad.normalized()), 0.9) << "face " << f;
  }
}

TEST(BuiltinCapsule, ClosedOutwardWithTheCapsuleArea) {
  const double r = 0.5, h = 1.0;
  const TriMesh m = make("builtin:capsule?r=0.5&h=1&n=96");
  expectClosed(m, 2);
  EXPECT_NEAR(m.area() / (4 * kPi * r * r + 2 * kPi * r * h), 1.0, 0.01);
  for (const Vec3f& p : m.positions) {  // distance r from the axis segment
    const double z = std::clamp(double(p.z()), -h / 2, h / 2);
    ASSERT_NEAR((p.cast<double>() - Vec3d(0, 0, z)).norm(), r, 1e-5);
  }
  for (int32_t f = 0; f < m.faceCount(); ++f) {
    const Vec3d c = centroid(m, f);
    const Vec3d out = c - Vec3d(0, 0, std::clamp(c.z(), -h / 2, h / 2));
    ASSERT_GT(m.faceNormal(f).cast<double>().dot(out.normalized()), 0.9) << "face " << f;
  }
}

TEST(BuiltinTorus, AreaMatchesAndClosedGenusOne) {
  for (const char* spec : {"builtin:torus", "builtin:torus?R=2&r=0.5", "builtin:torus?jitter=1&seed=3"}) {
    SCOPED_TRACE(spec);
    const TriMesh m = make(spec);
    const BuiltinSpec s = parseBuiltinSpec(spec);
    const double R = s.getDouble("R", 1), r = s.getDouble("r", 0.4);
    EXPECT_NEAR(m.area() / (4 * kPi * kPi * R * r), 1.0, 0.01);
    expectClosed(m, 0);
    // Outward: every face normal agrees with the exact normal at its centroid.
    for (int32_t f = 0; f < m.faceCount(); ++f)
      ASSERT_GT(m.faceNormal(f).cast<double>().dot(torusCurvatureAt(centroid(m, f), R, r).normal), 0.9);
  }
}

TEST(BuiltinTorus, JitteredVerticesLieOnTheTorusAndAreIrregular) {
  const TriMesh regular = make("builtin:torus?n=48");
  const TriMesh jittered = make("builtin:torus?n=48&jitter=1&seed=7");
  ASSERT_EQ(regular.vertexCount(), jittered.vertexCount());
  double moved = 0;
  for (int32_t v = 0; v < jittered.vertexCount(); ++v) {
    ASSERT_LT(torusDistance(jittered.positions[v].cast<double>(), 1.0, 0.4), 1e-6);
    moved = std::max(moved, double((jittered.positions[v] - regular.positions[v]).norm()));
  }
  EXPECT_GT(moved, 0.01);
  // Edge lengths vary much more than on the regular grid.
  auto edgeSpread = [](const TriMesh& m) {
    double lo = 1e9, hi = 0;
    for (const auto& t : m.triangles)
      for (int e = 0; e < 3; ++e) {
        const double l = (m.positions[t[e]] - m.positions[t[(e + 1) % 3]]).norm();
        lo = std::min(lo, l), hi = std::max(hi, l);
      }
    return hi / lo;
  };
  EXPECT_GT(edgeSpread(jittered), 2 * edgeSpread(regular));
  EXPECT_NE(make("builtin:torus?n=48&jitter=1&seed=8").positions, jittered.positions);
}

TEST(BuiltinTorus, ExactCurvature) {
  const double R = 1, r = 0.4;
  const TorusCurvature outer = torusCurvatureAt({R + r, 0, 0}, R, r);
  EXPECT_NEAR(outer.k1, 1 / r, 1e-12);
  EXPECT_NEAR(outer.k2, 1 / (R + r), 1e-12);
  EXPECT_NEAR(std::abs(outer.dir1.z()), 1, 1e-12);
  EXPECT_NEAR(std::abs(outer.dir2.y()), 1, 1e-12);
  EXPECT_NEAR(outer.normal.x(), 1, 1e-12);
  const TorusCurvature inner = torusCurvatureAt({0, R - r, 0}, R, r);
  EXPECT_NEAR(inner.k1, 1 / r, 1e-12);
  EXPECT_NEAR(inner.k2, -1 / (R - r), 1e-12);
  EXPECT_NEAR(inner.normal.y(), -1, 1e-12);  // outward from the tube: towards the z axis
  const TorusCurvature top = torusCurvatureAt({0, -R, r}, R, r);
  EXPECT_NEAR(top.k2, 0, 1e-12);
  // Frame is orthonormal everywhere; the normal curvature along dir1 matches a finite difference
  // of the normal (Rodrigues: dn = k ds along a principal direction).
  for (double u : {0.3, 2.0, -1.2})
    for (double v : {0.0, 1.0, 2.5, -2.0}) {
      const Vec3d p((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
      const TorusCurvature c = torusCurvatureAt(p, R, r);
      EXPECT_NEAR(c.dir1.dot(c.dir2), 0, 1e-12);
      EXPECT_NEAR(c.dir1.dot(c.normal), 0, 1e-12);
      EXPECT_NEAR(c.dir2.dot(c.normal), 0, 1e-12);
      EXPECT_GE(std::abs(c.k1), std::abs(c.k2));
      EXPECT_NEAR(torusDistance(p, R, r), 0, 1e-12);
      for (int d = 0; d < 2; ++d) {
        const Vec3d dir = d ? c.dir2 : c.dir1;
        const double h = 1e-5;
        const Vec3d q = p + h * dir;
        const Vec3d dn = torusCurvatureAt(q, R, r).normal - c.normal;
        EXPECT_NEAR(dn.dot(dir) / h, d ? c.k2 : c.k1, 1e-3);
      }
    }
}

TEST(BuiltinCylinder, OpenTubeWithTwoBoundaryLoops) {
  const TriMesh m = make("builtin:cylinder?r=0.5&h=2&n=40");
  const MeshTopology topo = MeshTopology::build(m);
  EXPECT_EQ(topo.boundaryEdges, 80);
  EXPECT_EQ(topo.componentCount, 1);
  EXPECT_NEAR(m.area() / (2 * kPi * 0.5 * 2), 1.0, 0.01);
  for (const Vec3f& p : m.positions) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.5, 1e-6);
    EXPECT_LE(std::abs(p.z()), 1.f + 1e-6f);
  }
  EXPECT_NEAR(m.bounds().hi.z() - m.bounds().lo.z(), 2.f, 1e-6);
  for (int32_t f = 0; f < m.faceCount(); ++f) {
    Vec3d radial = centroid(m, f);
    radial.z() = 0;
    ASSERT_GT(m.faceNormal(f).cast<double>().dot(radial.normalized()), 0.9);
  }
}

TEST(BuiltinPlane, SquareWithBoundary) {
  const TriMesh m = make("builtin:plane?size=3&n=10");
  EXPECT_EQ(m.faceCount(), 200);
  EXPECT_EQ(m.vertexCount(), 121);
  EXPECT_EQ(MeshTopology::build(m).boundaryEdges, 40);
  EXPECT_NEAR(m.area(), 9.0, 1e-4);
  for (int32_t f = 0; f < m.faceCount(); ++f) ASSERT_NEAR(m.faceNormal(f).z(), 1.f, 1e-6);
}

TEST(BuiltinSheets, TwoParallelComponentsSameOrientation) {
  const TriMesh m = make("builtin:sheets?gap=0.3&n=8&size=2");
  const MeshTopology topo = MeshTopology::build(m);
  EXPECT_EQ(topo.componentCount, 2);
  EXPECT_EQ(topo.boundaryEdges, 2 * 32);
  EXPECT_NEAR(m.area(), 8.0, 1e-4);
  int below = 0, above = 0;
  for (const Vec3f& p : m.positions) {
    ASSERT_NEAR(std::abs(p.z()), 0.15f, 1e-6);
    (p.z() < 0 ? below : above)++;
  }
  EXPECT_EQ(below, above);
  for (int32_t f = 0; f < m.faceCount(); ++f) ASSERT_NEAR(m.faceNormal(f).z(), 1.f, 1e-6);
}

}  // namespace
}  // namespace kinvis
