#include "kinvis/look/particle_defaults.hpp"

#include <algorithm>
#include <cmath>

namespace kinvis {

ParticleDefaults defaultParticles(double area, double worldPerPixel,
                                  const ParticleDefaultsOptions& o) {
  ParticleDefaults out;
  const double pixelArea = worldPerPixel * worldPerPixel;
  const bool valid = std::isfinite(area) && area > 0 && std::isfinite(pixelArea) && pixelArea > 0;
  // A surface facing the viewer shows area / pixelArea pixels; one particle per spacing^2 of them.
  const double wanted = valid ? area / (pixelArea * double(o.spacingPixels) * o.spacingPixels) : 0;
  out.count = size_t(std::clamp(std::round(wanted), double(o.minCount), double(o.maxCount)));
  out.spacingPixels =
      valid ? float(std::sqrt(area / double(out.count) / pixelArea)) : o.spacingPixels;
  out.sizePixels = std::clamp(o.sizeFraction * out.spacingPixels, o.minSizePixels, o.maxSizePixels);
  return out;
}

}  // namespace kinvis
