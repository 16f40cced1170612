#include "kinvis/api/metric_values.hpp"

namespace kinvis {

std::vector<MetricValue> metricValues(const SimulationMetrics& m, const Simulation& sim, double seconds) {
  const SimulationOptions& o = sim.options();
  const double particleSteps = double(m.particles) * double(m.steps);
  return {
      {"particles", double(m.particles)},
      {"steps", double(m.steps)},
      {"seconds", seconds},
      {"particle_steps_per_second", seconds > 0 ? particleSteps / seconds : 0.0},
      {"surface_distance_max", m.surfaceDistanceMax},
      {"surface_distance_max_rel", m.surfaceDistanceMaxRel},
      {"pcd_alignment", m.pcdAlignment},
      {"pcd_samples", double(m.pcdSamples)},
      {"direction_consistency", m.directionConsistency},
      {"nn_distance_cv", m.nnDistanceCv},
      {"nn_distance_mean", m.nnDistanceMean},
      {"speed_error_max", m.speedError},
      {"nan_count", double(m.nanCount)},
      {"curvature_density_ratio", m.curvatureDensityRatio},
      {"respawns", double(sim.respawnCount())},
      {"spacing", sim.spacing()},
      {"speed", sim.speed()},
      {"flock_radius", o.flockRadius},
      {"repel_radius", o.repelRadius},
      {"lifetime", o.lifetime},
      {"state_bytes_per_particle", double(ParticleSet::bytesPerParticle())},
  };
}

}  // namespace kinvis
