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

// Written on scalar components (no Eigen expressions): loops over particles that call these
// vectorise across particles.

/// Some unit vector perpendicular to unit n (deterministic).
inline Vec3f perpendicular(const Vec3f& n) {
  // n x (1, 0, 0) or n x (0, 1, 0), whichever axis is further from n.
  const bool crossX = std::abs(n.x()) < 0.6f;
  const float px = crossX ? 0.f : -n.z(), py = crossX ? n.z() : 0.f, pz = crossX ? -n.y() : n.x();
  const float len2 = px * px + py * py + pz * pz;
  const float inv = len2 > 0 ? 1.f / std::sqrt(len2) : 0.f;
  return {px * inv, py * inv, pz * inv};
}

/// Eigen-decomposes the symmetric tensor s = (xx, xy, xz, yy, yz, zz) restricted to the plane
/// perpendicular to unit n. `flat` (1/world units) is a curvature below which the direction is
/// treated as undefined, so c_m falls to 0 in flat and umbilic regions alike.
inline PrincipalFrame principalFrame(const std::array<float, 6>& s, const Vec3f& n, float flat) {
  const Vec3f t1 = perpendicular(n);
  const Vec3f t2(n.y() * t1.z() - n.z() * t1.y(), n.z() * t1.x() - n.x() * t1.z(), n.x() * t1.y() - n.y() * t1.x());
  // a = t1.S.t1, b = t2.S.t1, c = t2.S.t2
  const float s1x = s[0] * t1.x() + s[1] * t1.y() + s[2] * t1.z();
  const float s1y = s[1] * t1.x() + s[3] * t1.y() + s[4] * t1.z();
  const float s1z = s[2] * t1.x() + s[4] * t1.y() + s[5] * t1.z();
  const float s2x = s[0] * t2.x() + s[1] * t2.y() + s[2] * t2.z();
  const float s2y = s[1] * t2.x() + s[3] * t2.y() + s[4] * t2.z();
  const float s2z = s[2] * t2.x() + s[4] * t2.y() + s[5] * t2.z();
  const float a = t1.x() * s1x + t1.y() * s1y + t1.z() * s1z;
  const float b = t2.x() * s1x + t2.y() * s1y + t2.z() * s1z;
  const float c = t2.x() * s2x + t2.y() * s2y + t2.z() * s2z;
  const float mean = 0.5f * (a + c), half = 0.5f * (a - c);
  const float radius = std::sqrt(half * half + b * b);
  const float hi = mean + radius, lo = mean - radius;
  // Eigenvector of [[a, b], [b, c]] for hi, without trigonometry: (half + radius, b) when a >= c,
  // else (b, radius - half). Both solve (A - hi) v = 0, and the one chosen is at least radius
  // long, so it is well conditioned. Umbilic (radius = 0): any direction.
  float vx = half >= 0 ? half + radius : b, vy = half >= 0 ? b : radius - half;
  const float len2 = vx * vx + vy * vy;
  const float inv = len2 > 0 ? 1.0f / std::sqrt(len2) : 0.f;
  vx = len2 > 0 ? vx * inv : 1.f, vy = len2 > 0 ? vy * inv : 0.f;
  // The larger magnitude is first: lo's vector is hi's turned 90 degrees.
  const bool swap = std::abs(lo) > std::abs(hi);
  const float k1 = swap ? lo : hi, k2 = swap ? hi : lo;
  const float ux = swap ? -vy : vx, uy = swap ? vx : vy;
  PrincipalFrame f;
  f.d1 = Vec3f(ux * t1.x() + uy * t2.x(), ux * t1.y() + uy * t2.y(), ux * t1.z() + uy * t2.z());
  f.k1 = k1;
  f.k2 = k2;
  f.anisotropy = (std::abs(k1) - std::abs(k2)) / (std::abs(k1) + std::abs(k2) + flat);
  return f;
}

}  // namespace kinvis
