#include "metrics_json.hpp"

#include <algorithm>
#include <limits>

#include "kinvis/particles/volume_domain.hpp"

namespace kinvis::app {

nlohmann::json rulesJson(Simulation& sim) {
  nlohmann::json rules = nlohmann::json::object();
  for (auto& rule : sim.rules()) {
    nlohmann::json r = {{"enabled", rule->enabled}};
    for (const RuleParam& p : rule->params()) r[p.name] = *p.value;
    rules[rule->name()] = r;
  }
  return rules;
}

nlohmann::json volumeJson(const VolumeDomain& domain, const ParticleSet& particles) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
  size_t admitted = 0;
  for (size_t i = 0; i < particles.size(); ++i) {
    const double iso = particles.iso[i];
    lo = std::min(lo, iso), hi = std::max(hi, iso), sum += iso;
    admitted += domain.admits(particles, i) ? 1 : 0;
  }
  const double n = double(std::max<size_t>(particles.size(), 1));
  nlohmann::json j;
  j["iso_min"] = particles.size() ? lo : 0.0;
  j["iso_max"] = particles.size() ? hi : 0.0;
  j["iso_mean"] = sum / n;
  j["ptf_admitted_fraction"] = double(admitted) / n;
  j["ptf"] = {{"scalars", domain.ptf().scalars()}, {"weights", domain.ptf().weights()}};
  return j;
}

nlohmann::json metricsJson(const SimulationMetrics& m, Simulation& sim, double seconds) {
  const SimulationOptions& o = sim.options();
  nlohmann::json j;
  j["particles"] = m.particles;
  j["steps"] = m.steps;
  j["seconds"] = seconds;
  j["particle_steps_per_second"] = seconds > 0 ? double(m.particles) * double(m.steps) / seconds : 0.0;
  j["surface_distance_max"] = m.surfaceDistanceMax;
  j["surface_distance_max_rel"] = m.surfaceDistanceMaxRel;
  j["pcd_alignment"] = m.pcdAlignment;
  j["pcd_samples"] = m.pcdSamples;
  j["direction_consistency"] = m.directionConsistency;
  j["nn_distance_cv"] = m.nnDistanceCv;
  j["nn_distance_mean"] = m.nnDistanceMean;
  j["speed_error_max"] = m.speedError;
  j["nan_count"] = m.nanCount;
  j["curvature_density_ratio"] = m.curvatureDensityRatio;
  j["respawns"] = sim.respawnCount();
  j["spacing"] = sim.spacing();
  j["speed"] = sim.speed();
  j["seed"] = o.seed;
  j["flock_radius"] = o.flockRadius;
  j["repel_radius"] = o.repelRadius;
  j["lifetime"] = o.lifetime;
  j["state_bytes_per_particle"] = ParticleSet::bytesPerParticle();
  nlohmann::json enabled = nlohmann::json::array();
  for (auto& rule : sim.rules())
    if (rule->enabled) enabled.push_back(rule->name());
  j["rules"] = {{"enabled", enabled}, {"parameters", rulesJson(sim)}};
  if (const auto* volume = dynamic_cast<const VolumeDomain*>(&sim.domain()))
    j["volume"] = volumeJson(*volume, sim.particles());
  return j;
}

}  // namespace kinvis::app
