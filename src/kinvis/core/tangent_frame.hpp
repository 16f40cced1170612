#pragma once
// Principal directions from a curvature tensor restricted to a tangent plane: shared by the
// surface domain (interpolated vertex tensors) and the level sets of volumes (the Hessian over
// the gradient magnitude).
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

/// Some unit vector perpendicular to unit n (deterministic).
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
  const float hi = mean + radius, lo = mean - radius;
  // Eigenvector of [[a, b], [b, c]] for hi, without trigonometry: (half + radius, b) when a >= c,
  // else (b, radius - half). Both solve (A - hi) v = 0, and the one chosen is at least radius
  // long, so it is well conditioned. Umbilic (radius = 0): any direction.
  float vx, vy;
  if (half >= 0) {
    vx = half + radius, vy = b;
  } else {
    vx = b, vy = radius - half;
  }
  const float len2 = vx * vx + vy * vy;
  if (len2 > 0) {
    const float inv = 1.0f / std::sqrt(len2);
    vx *= inv, vy *= inv;
  } else {
    vx = 1, vy = 0;
  }
  float k1 = hi, k2 = lo;
  if (std::abs(lo) > std::abs(hi)) {  // the larger magnitude is first: lo's vector is hi's turned 90°
    k1 = lo, k2 = hi;
    const float t = vx;
    vx = -vy, vy = t;
  }
  PrincipalFrame f;
  f.d1 = vx * t1 + vy * t2;
  f.k1 = k1;
  f.k2 = k2;
  f.anisotropy = (std::abs(k1) - std::abs(k2)) / (std::abs(k1) + std::abs(k2) + flat);
  return f;
}

}  // namespace kinvis
