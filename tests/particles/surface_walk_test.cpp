// Sec. IV-A on meshes: walking keeps a particle on the surface, moves it the requested distance
// along a geodesic, unfolds directions across edges and reflects at boundaries.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_fixture.hpp"

namespace kinvis {
namespace {

using test::builtinDomain;

// Starts at the face nearest to `point`, at its centroid.
int32_t faceNear(const SurfaceDomain& d, const Vec3f& point) {
  int32_t best = 0;
  float bestDist = 1e30f;
  for (int32_t f = 0; f < d.mesh().faceCount(); ++f) {
    const float dist = (d.pointOn(f, 1.f / 3, 1.f / 3) - point).norm();
    if (dist < bestDist) bestDist = dist, best = f;
  }
  return best;
}

TEST(SurfaceWalk, StraightLineOnAPlaneHasTheRequestedLength) {
  auto d = builtinDomain("builtin:plane?size=2&n=16");
  const int32_t f = faceNear(*d, Vec3f(-0.5f, -0.3f, 0));
  const Vec3f start = d->pointOn(f, 1.f / 3, 1.f / 3);
  const Vec3f dir = Vec3f(1, 0.4f, 0).normalized();
  const SurfaceWalk w = d->walk(f, 1.f / 3, 1.f / 3, dir, 0.8f);
  const Vec3f end = d->pointOn(w.face, w.u, w.v);
  EXPECT_GT(w.edgesCrossed, 3);  // the walk really crossed triangles
  EXPECT_NEAR((end - start).norm(), 0.8f, 1e-5f);
  EXPECT_NEAR((end - start).normalized().dot(dir), 1.f, 1e-6f);
  EXPECT_NEAR(w.direction.dot(dir), 1.f, 1e-6f);
  EXPECT_FALSE(w.hitBoundary);
}

TEST(SurfaceWalk, BoundaryReflectsAndKeepsTheParticleInside) {
  auto d = builtinDomain("builtin:plane?size=2&n=16");
  const int32_t f = faceNear(*d, Vec3f(0.8f, 0, 0));
  const SurfaceWalk w = d->walk(f, 1.f / 3, 1.f / 3, Vec3f(1, 0, 0), 0.6f);
  const Vec3f end = d->pointOn(w.face, w.u, w.v);
  EXPECT_TRUE(w.hitBoundary);
  EXPECT_LT(end.x(), 1.f + 1e-6f);
  EXPECT_LT(w.direction.x(), -0.99f);  // bounced back
  // Path length is conserved by the reflection: 0.6 = (1 - x0) + (1 - x1).
  const float x0 = d->pointOn(f, 1.f / 3, 1.f / 3).x();
  EXPECT_NEAR((1 - x0) + (1 - end.x()), 0.6f, 1e-4f);
}

TEST(SurfaceWalk, AroundACylinderReturnsToTheStart) {
  // A circle around the tube is a geodesic: walking its length (of the inscribed polygon) returns.
  const int n = 48;
  auto d = builtinDomain("builtin:cylinder?r=0.5&h=2&n=48");
  const int32_t f = faceNear(*d, Vec3f(0.5f, 0, 0));
  const Vec3f start = d->pointOn(f, 1.f / 3, 1.f / 3);
  const Vec3f tangent = Vec3f(0, 0, 1).cross(d->mesh().faceNormal(f)).normalized();
  const float polygonPerimeter = 2 * n * 0.5f * std::sin(std::numbers::pi_v<float> / n);
  // The centroid sits inside the facet, slightly closer to the axis than the vertices.
  const float apothem = std::hypot(start.x(), start.y());
  const float perimeter = polygonPerimeter * apothem / (0.5f * std::cos(std::numbers::pi_v<float> / n));
  const SurfaceWalk w = d->walk(f, 1.f / 3, 1.f / 3, tangent, perimeter);
  const Vec3f end = d->pointOn(w.face, w.u, w.v);
  EXPECT_GE(w.edgesCrossed, n - 1);
  EXPECT_LT((end - start).norm(), 2e-3f);
  EXPECT_NEAR(w.direction.dot(tangent), 1.f, 1e-3f);
}

TEST(SurfaceWalk, StaysOnTheSphereOverLongWalks) {
  auto d = builtinDomain("builtin:sphere");
  int32_t f = 0;
  float u = 0.2f, v = 0.3f;
  Vec3f dir = (d->pointOn(0, 1, 0) - d->pointOn(0, 0, 0)).normalized();
  for (int k = 0; k < 2000; ++k) {
    const SurfaceWalk w = d->walk(f, u, v, dir, 0.05f);
    f = w.face, u = w.u, v = w.v, dir = w.direction;
    ASSERT_GE(u, 0.f);
    ASSERT_GE(v, 0.f);
    ASSERT_LE(u + v, 1.f + 1e-5f);
    ASSERT_NEAR(dir.norm(), 1.f, 1e-5f);
    ASSERT_NEAR(dir.dot(d->mesh().faceNormal(f)), 0.f, 1e-5f);  // tangent to its face
  }
}

}  // namespace
}  // namespace kinvis
