#pragma once
// The metrics JSON of DESIGN.md, shared by `simulate`, `render` and `bench`.
#include <nlohmann/json.hpp>

#include "kinvis/particles/metrics.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/volume_domain.hpp"

namespace kinvis::app {

/// Metrics plus the rules and parameters in force; `seconds` is the wall time of stepping only.
nlohmann::json metricsJson(const SimulationMetrics& m, Simulation& sim, double seconds);
/// Volume inputs: the particles' isovalues (min, max, mean), the fraction the PTF admits
/// (PTF(iso) > 0) and the PTF's control points (absolute scalars), under "volume" in metrics.
nlohmann::json volumeJson(const VolumeDomain& domain, const ParticleSet& particles);
/// The rule list with every parameter, as recorded in metrics and presets.
nlohmann::json rulesJson(Simulation& sim);

}  // namespace kinvis::app
