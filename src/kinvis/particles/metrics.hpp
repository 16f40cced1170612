#pragma once
// The measures of DESIGN.md "Metrics JSON", computed over the current state, so that each rule's
// effect is a number (pcd_alignment, direction_consistency, nn_distance_cv, ...).
#include <cstdint>

#include "kinvis/particles/simulation.hpp"

namespace kinvis {

/// Metrics of one state; definitions in DESIGN.md.
struct SimulationMetrics {
  size_t particles = 0;
  uint64_t steps = 0;
  double surfaceDistanceMax = 0;      ///< world units
  double surfaceDistanceMaxRel = 0;   ///< divided by the bounding-box diagonal
  double pcdAlignment = 0;            ///< mean |d . c| where anisotropy > 0.2 (random: 2/pi)
  size_t pcdSamples = 0;              ///< particles that entered pcd_alignment
  double directionConsistency = 0;    ///< mean d . F/|F| over particles with neighbours (random: 0)
  double nnDistanceCv = 0;            ///< std / mean of nearest-neighbour distances
  double nnDistanceMean = 0;          ///< world units
  double speedError = 0;              ///< max | |d| - 1 | over particles
  size_t nanCount = 0;                ///< particles with a non-finite position or direction
  /// Particles per area in the quarter of the surface (by area) with the lowest |k1| over that in
  /// the quarter with the highest (uniform: 1; density.curvature > 0 raises it); 1 where |k1| does
  /// not vary over the surface (its quartiles agree to 1 %).
  double curvatureDensityRatio = 1;
};

/// Refreshes the simulation's frames and neighbour sums and measures the current state.
SimulationMetrics measure(Simulation& simulation);

/// Mean of d . a over the particles with finite directions, `a` a world direction (normalized
/// here): how much the flow heads along a (Sec. IV-C, preferred direction; random: 0, all along a: 1).
double meanDirectionAlong(const ParticleSet& particles, const Vec3f& axis);

}  // namespace kinvis
