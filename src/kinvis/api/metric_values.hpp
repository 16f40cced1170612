#pragma once
// The metrics of a simulation state under the names every front end reports them by
// (DESIGN.md "Metrics"): the command line's metrics JSON, Python's Simulation.metrics(), and
// the ParaView plugin's field data all take their keys and values from here.
#include <string>
#include <utility>
#include <vector>

#include "kinvis/particles/metrics.hpp"
#include "kinvis/particles/simulation.hpp"

namespace kinvis {

/// One named number of a metrics record.
struct MetricValue {
  std::string name;  ///< e.g. "pcd_alignment"
  double value = 0;
};

/// The scalar metrics of `m` measured on `simulation` after `seconds` of stepping, in report
/// order: particles, steps, seconds, particle_steps_per_second, surface_distance_max, ...,
/// state_bytes_per_particle. (The seed, a 64-bit integer, the rules and the volume's PTF are
/// reported beside these.)
std::vector<MetricValue> metricValues(const SimulationMetrics& m, const Simulation& simulation, double seconds);

}  // namespace kinvis
