#include "metrics_json.hpp"

#include <algorithm>
#include <limits>

#include "kinvis/api/metric_values.hpp"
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
  nlohmann::json j;
  // Counts stay integers in the JSON, as they always were.
  for (const MetricValue& v : metricValues(m, sim, seconds)) {
    const bool count = v.name == "particles" || v.name == "steps" || v.name == "pcd_samples" ||
                       v.name == "nan_count" || v.name == "respawns" ||
                       v.name == "state_bytes_per_particle";
    if (count)
      j[v.name] = uint64_t(v.value);
    else
      j[v.name] = v.value;
  }
  j["seed"] = sim.options().seed;
  nlohmann::json enabled = nlohmann::json::array();
  for (auto& rule : sim.rules())
    if (rule->enabled) enabled.push_back(rule->name());
  j["rules"] = {{"enabled", enabled}, {"parameters", rulesJson(sim)}};
  if (const auto* volume = dynamic_cast<const VolumeDomain*>(&sim.domain()))
    j["volume"] = volumeJson(*volume, sim.particles());
  return j;
}

}  // namespace kinvis::app
