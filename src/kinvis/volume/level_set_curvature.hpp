#pragma once
// Curvature of the level set through a point from the gradient and Hessian of the field
// (Kindlmann et al. 2003, "Curvature-based transfer functions", Sec. 3): with n = g / |g| and
// P = I - n n^T, the shape operator is G = P H P / |g|; its two tangent eigenvalues are the
// principal curvatures. Sign: positive where the level set bends away from +g, so the level
// sets of f = |x| (spheres, g outward) have k1 = k2 = +1/r, the convention of builtin meshes.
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
/// eps (1/world units) is the curvature below which a direction counts as undefined.
LevelSetFrame levelSetFrame(const Vec3f& g, const float h[6], float eps);

}  // namespace kinvis
