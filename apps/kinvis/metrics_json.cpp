#include "metrics_json.hpp"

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
  return j;
}

}  // namespace kinvis::app
