#include "kinvis/volume/level_set_curvature.hpp"

#include <cmath>

namespace kinvis {

Vec3f anyPerpendicular(const Vec3f& n) {
  // Cross with the axis least aligned with n.
  const Vec3f a = n.cwiseAbs();
  const Vec3f e = (a.x() <= a.y() && a.x() <= a.z()) ? Vec3f::UnitX()
                  : (a.y() <= a.z())                  ? Vec3f::UnitY()
                                                      : Vec3f::UnitZ();
  return n.cross(e).normalized();
}

LevelSetFrame levelSetFrame(const Vec3f& g, const float h[6], float eps) {
  LevelSetFrame out;
  const float gm = g.norm();
  out.gradientMagnitude = gm;
  if (!(gm > 1e-20f) || !std::isfinite(gm)) {
    out.dir1 = Vec3f::UnitX();
    return out;
  }
  const Vec3f n = g / gm;
  out.normal = n;
  const Vec3f t1 = anyPerpendicular(n);
  const Vec3f t2 = n.cross(t1);
  Mat3f H;
  H << h[0], h[1], h[2], h[1], h[3], h[4], h[2], h[4], h[5];
  // Shape operator P H P / |g| restricted to the tangent basis (t1, t2).
  const Vec3f Ht1 = H * t1, Ht2 = H * t2;
  const float a = t1.dot(Ht1) / gm, b = t1.dot(Ht2) / gm, c = t2.dot(Ht2) / gm;
  const float mean = 0.5f * (a + c), half = 0.5f * (a - c);
  const float d = std::sqrt(half * half + b * b);
  const float lp = mean + d, lm = mean - d;
  const float theta = 0.5f * std::atan2(2 * b, a - c);  // direction of eigenvalue lp
  const Vec3f vp = std::cos(theta) * t1 + std::sin(theta) * t2;
  if (std::fabs(lp) >= std::fabs(lm)) {
    out.k1 = lp, out.k2 = lm, out.dir1 = vp;
  } else {
    out.k1 = lm, out.k2 = lp, out.dir1 = n.cross(vp);
  }
  const float s = std::fabs(out.k1) + std::fabs(out.k2);
  out.anisotropy = std::isfinite(s) ? (std::fabs(out.k1) - std::fabs(out.k2)) / (s + eps) : 0.f;
  return out;
}

}  // namespace kinvis
