#pragma once
// The default particle budget and size for a view (docs/particles.md "Default count and size"):
// enough particles that their mean spacing on screen is a few pixels whatever the model, and dots
// a fixed fraction of that spacing.
#include <cstddef>

namespace kinvis {

/// The target spacing and the clamps of defaultParticles.
struct ParticleDefaultsOptions {
  float spacingPixels = 7;    ///< wanted mean spacing sqrt(area / count), pixels at the target
  float sizeFraction = 0.6f;  ///< particle diameter / mean spacing
  size_t minCount = 1000, maxCount = 100000;    ///< count clamps (small views, huge surfaces)
  float minSizePixels = 2, maxSizePixels = 12;  ///< diameter clamps, pixels
};

/// What defaultParticles chose.
struct ParticleDefaults {
  size_t count = 0;         ///< particle budget
  float sizePixels = 0;     ///< particle diameter, pixels
  float spacingPixels = 0;  ///< mean spacing sqrt(area / count) the count gives, pixels
};

/// count = area / (spacingPixels * worldPerPixel)^2, clamped; size = sizeFraction times the
/// spacing that count gives, clamped. `area`: where particles live (a mesh's surface, a volume's
/// PTF-weighted level-set area), world units^2; `worldPerPixel`: world size of a pixel at the
/// camera's target (CameraView::worldPerPixel). Non-finite or non-positive inputs give minCount.
ParticleDefaults defaultParticles(double area, double worldPerPixel,
                                  const ParticleDefaultsOptions& options = {});

}  // namespace kinvis
