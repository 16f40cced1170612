#pragma once
// Small math types shared by every layer. Simulation state is float; precomputation is double.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>

namespace kinvis {

using Vec2f = Eigen::Vector2f;
using Vec2d = Eigen::Vector2d;
using Vec3f = Eigen::Vector3f;
using Vec4f = Eigen::Vector4f;
using Vec3d = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;
using Mat3f = Eigen::Matrix3f;
using Mat3d = Eigen::Matrix3d;
using Mat4f = Eigen::Matrix4f;

/// Axis-aligned box in world units; empty until a point is added.
struct Box3 {
  Vec3f lo{Vec3f::Constant(std::numeric_limits<float>::infinity())};
  Vec3f hi{Vec3f::Constant(-std::numeric_limits<float>::infinity())};

  /// Grows the box to contain p.
  void extend(const Vec3f& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  /// True when no point was added.
  bool empty() const { return !(lo.x() <= hi.x()); }
  /// Length of the diagonal, world units (0 for an empty box).
  float diagonal() const { return empty() ? 0.f : (hi - lo).norm(); }
  /// Centre of the box.
  Vec3f center() const { return 0.5f * (lo + hi); }
};

}  // namespace kinvis
