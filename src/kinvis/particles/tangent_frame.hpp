#pragma once
// Principal directions from a curvature tensor restricted to a tangent plane: shared by the
// surface domain (interpolated vertex tensors) and the volume domain (projected Hessian).
#include <array>
#include <cmath>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// Principal curvatures and the first principal direction at a point.
struct PrincipalFrame {
  Vec3f d1;          ///< unit first principal direction (sign arbitrary), tangent
  float k1, k2;      ///< |k1| >= |k2|, 1/world units
  float anisotropy;  ///< c_m of Sec. IV-B Eq. 2: (|k1|-|k2|)/(|k1|+|k2|+flat), in [0, 1)
};

/// Any unit vector perpendicular to unit n.
inline Vec3f perpendicular(const Vec3f& n) {
  const Vec3f a = std::abs(n.x()) < 0.6f ? Vec3f(1, 0, 0) : Vec3f(0, 1, 0);
  return n.cross(a).normalized();
}

/// Eigen-decomposes the symmetric tensor s = (xx, xy, xz, yy, yz, zz) restricted to the plane
/// perpendicular to unit n. `flat` (1/world units) is a curvature below which the direction is
/// treated as undefined, so c_m falls to 0 in flat and umbilic regions alike.
inline PrincipalFrame principalFrame(const std::array<float, 6>& s, const Vec3f& n, float flat) {
  const Vec3f t1 = perpendicular(n);
  const Vec3f t2 = n.cross(t1);
  auto apply = [&](const Vec3f& x) {
    return Vec3f(s[0] * x.x() + s[1] * x.y() + s[2] * x.z(), s[1] * x.x() + s[3] * x.y() + s[4] * x.z(),
                 s[2] * x.x() + s[4] * x.y() + s[5] * x.z());
  };
  const Vec3f st1 = apply(t1);
  const float a = t1.dot(st1), b = t2.dot(st1), c = t2.dot(apply(t2));
  const float mean = 0.5f * (a + c), half = 0.5f * (a - c);
  const float radius = std::sqrt(half * half + b * b);
  const float hi = mean + radius, lo = mean - radius;  // hi belongs to angle theta
  float theta = 0.5f * std::atan2(2 * b, a - c);
  float k1 = hi, k2 = lo;
  if (std::abs(lo) > std::abs(hi)) {
    k1 = lo, k2 = hi;
    theta += 0.5f * float(M_PI);
  }
  PrincipalFrame f;
  f.d1 = std::cos(theta) * t1 + std::sin(theta) * t2;
  f.k1 = k1;
  f.k2 = k2;
  f.anisotropy = (std::abs(k1) - std::abs(k2)) / (std::abs(k1) + std::abs(k2) + flat);
  return f;
}

}  // namespace kinvis
