#pragma once
// Curvature of the level set through a point from the gradient and Hessian of the field
// (Kindlmann et al. 2003, "Curvature-based transfer functions", Sec. 3): with n = g / |g| and
// P = I - n n^T, the shape operator is G = P H P / |g|; its two tangent eigenvalues are the
// principal curvatures. Sign: positive where the level set bends away from +g, so the level
// sets of f = |x| (spheres, g outward) have k1 = k2 = +1/r, the convention of builtin meshes.
#include <array>
#include <cmath>
#include <limits>

#include "kinvis/core/tangent_frame.hpp"
#include "kinvis/core/types.hpp"

namespace kinvis {

/// Principal frame of a level set at one point, world frame.
struct LevelSetFrame {
  Vec3f normal{0, 0, 1};     ///< g / |g| ((0,0,1) where |g| = 0)
  Vec3f dir1{1, 0, 0};       ///< unit first principal direction (|k1| >= |k2|), tangent
  float k1 = 0, k2 = 0;      ///< principal curvatures, 1/world units, |k1| >= |k2|
  float anisotropy = 0;      ///< (|k1| - |k2|) / (|k1| + |k2| + eps): the confidence c_m in [0, 1]
  float gradientMagnitude = 0;  ///< |g|
};

/// Frame from gradient g (1/world units) and Hessian h = xx, xy, xz, yy, yz, zz (1/world^2).
/// eps (1/world units) is the curvature below which a direction counts as undefined. Inline and
/// branch-free, so that loops over many particles vectorise.
inline LevelSetFrame levelSetFrame(const Vec3f& g, const float h[6], float eps) {
  LevelSetFrame out;
  const float gm = std::sqrt(g.x() * g.x() + g.y() * g.y() + g.z() * g.z());
  out.gradientMagnitude = gm;
  // |g| in (1e-20, inf): the normal is defined. (Comparisons rather than std::isfinite, which the
  // vectoriser does not take.)
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float inv = gm > 1e-20f && gm < kInf ? 1.f / gm : 0.f;
  const bool defined = inv > 0.f;
  const Vec3f n = defined ? Vec3f(g.x() * inv, g.y() * inv, g.z() * inv) : Vec3f(0, 0, 1);
  // The shape operator P H P / |g|: its restriction to the tangent plane is that of H / |g|.
  const std::array<float, 6> shape{h[0] * inv, h[1] * inv, h[2] * inv, h[3] * inv, h[4] * inv, h[5] * inv};
  const PrincipalFrame pf = principalFrame(shape, n, eps);
  out.normal = n;
  out.dir1 = defined ? pf.d1 : Vec3f(1, 0, 0);
  out.k1 = defined ? pf.k1 : 0.f, out.k2 = defined ? pf.k2 : 0.f;
  out.anisotropy = defined && std::abs(pf.anisotropy) < kInf ? pf.anisotropy : 0.f;  // NaN fails too
  return out;
}

}  // namespace kinvis
