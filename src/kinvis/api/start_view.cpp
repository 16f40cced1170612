#include "kinvis/api/start_view.hpp"

#include <cstdio>

#include "kinvis/core/log.hpp"
#include "kinvis/look/particle_defaults.hpp"

namespace kinvis {

ViewConvention viewConventionOf(const LoadedInput& input) {
  return viewConventionOf(input.volume.get());
}

Camera startCamera(const LoadedInput& input, const std::string& spec, float aspect) {
  return startCamera(input.domain->bounds(), viewConventionOf(input), aspect, spec);
}

std::string applyParticleDefaults(size_t& particles, float& particleSize, const Domain& domain,
                                  const CameraView& view) {
  std::string chosen;
  if (particles == 0) {
    const ParticleDefaults d = defaultParticles(domain.area(), view.worldPerPixel);
    particles = d.count;
    const bool sized = particleSize <= 0;
    if (sized) particleSize = d.sizePixels;
    char size[48] = "";
    if (sized) std::snprintf(size, sizeof size, " of %.1f px", particleSize);
    char line[220];
    std::snprintf(line, sizeof line, "%zu particles%s: a mean spacing of %.1f px at %dx%d; ", d.count,
                  size, d.spacingPixels, view.width, view.height);
    chosen = line + log::spelled("particles") + (sized ? ", " + log::spelled("particle_size") : "") +
             " to change";
  }
  if (particleSize <= 0) particleSize = kDefaultParticleSize;
  return chosen;
}

}  // namespace kinvis
