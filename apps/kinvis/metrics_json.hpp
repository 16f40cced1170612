#pragma once
// The metrics JSON of DESIGN.md, shared by `simulate`, `render` and `bench`.
#include <nlohmann/json.hpp>

#include "kinvis/particles/metrics.hpp"
#include "kinvis/particles/simulation.hpp"

namespace kinvis::app {

/// Metrics plus the rules and parameters in force; `seconds` is the wall time of stepping only.
nlohmann::json metricsJson(const SimulationMetrics& m, Simulation& sim, double seconds);
/// The rule list with every parameter, as recorded in metrics and presets.
nlohmann::json rulesJson(Simulation& sim);

}  // namespace kinvis::app
