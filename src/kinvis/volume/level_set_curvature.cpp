#include "kinvis/volume/level_set_curvature.hpp"

#include <cmath>

#include "kinvis/core/tangent_frame.hpp"

namespace kinvis {

LevelSetFrame levelSetFrame(const Vec3f& g, const float h[6], float eps) {
  LevelSetFrame out;
  const float gm = g.norm();
  out.gradientMagnitude = gm;
  if (!(gm > 1e-20f) || !std::isfinite(gm)) {
    out.dir1 = Vec3f::UnitX();
    return out;
  }
  const float inv = 1.f / gm;
  out.normal = g * inv;
  // The shape operator P H P / |g|: its restriction to the tangent plane is that of H / |g|.
  const std::array<float, 6> shape{h[0] * inv, h[1] * inv, h[2] * inv, h[3] * inv, h[4] * inv, h[5] * inv};
  const PrincipalFrame pf = principalFrame(shape, out.normal, eps);
  out.dir1 = pf.d1;
  out.k1 = pf.k1, out.k2 = pf.k2;
  out.anisotropy = std::isfinite(pf.anisotropy) ? pf.anisotropy : 0.f;
  return out;
}

}  // namespace kinvis
