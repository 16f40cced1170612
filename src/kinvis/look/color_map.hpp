#pragma once
// Colour maps for scalar values on particles (Sec. IV-E: curvature or gradient magnitude).
#include "kinvis/core/types.hpp"

namespace kinvis {

/// A bright perceptual map (plasma-like: blue, magenta, orange, yellow) at t in [0,1] (clamped).
Vec3f plasmaColor(float t);

}  // namespace kinvis
