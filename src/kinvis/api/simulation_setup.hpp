#pragma once
// Building a Simulation the way the public API describes it (docs/api.md "Simulation"): the
// budget and options, which rules run and their parameters. The command line's shared options,
// presets, Python keyword arguments and ParaView properties all end up here.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/particles/domain.hpp"
#include "kinvis/particles/simulation.hpp"

namespace kinvis {

/// The preferred-direction rule as asked for (Eq. 4): a world direction, or "down".
struct PreferSetup {
  std::optional<Vec3f> direction;  ///< world direction; nullopt = SimulationSetup::down
  std::optional<float> k;          ///< weight in [0, 1]; nullopt = the rule's default
};

/// One rule parameter by name, e.g. {"density", "rate", 0.01} (Rule::params()).
struct RuleParameterValue {
  std::string rule, parameter;
  float value = 0;
};

/// Which rules run and how. With nothing set, pcd, flock, repel and density run and prefer does
/// not (DESIGN.md); `enabled` names exactly the rules to run; a weight turns its rule on.
struct RuleSetup {
  std::optional<std::vector<std::string>> enabled;  ///< rules; {} or {"none"} = the constraint only
  std::optional<float> pcd, flock, repel;           ///< weights k_c, k_f, repulsion in [0, 1]
  std::optional<PreferSetup> prefer;                ///< turns the prefer rule on
  std::optional<bool> density;                      ///< density control on or off
  std::vector<RuleParameterValue> parameters;       ///< applied last, each range-checked
};

/// Particle budget when none is given and there is no view to choose it from.
inline constexpr size_t kDefaultParticleBudget = 10000;

/// Everything makeSimulation needs besides the domain.
struct SimulationSetup {
  /// particles (0 = from the start view in renderSequence, else kDefaultParticleBudget), seed,
  /// speed, radii, lifetime.
  SimulationOptions options{0};
  RuleSetup rules;
  /// World direction "down" means for the prefer rule: minus the up of the view the job starts
  /// with (+Y up when there is none).
  Vec3f down{0, -1, 0};
};

/// Builds the simulation. ParameterError("particles" | "rules" | "prefer" | "RULE.PARAM", ...)
/// for a bad value.
std::unique_ptr<Simulation> makeSimulation(const SimulationSetup& setup, std::shared_ptr<const Domain> domain);

/// Sets one rule parameter, range-checked: ParameterError("RULE.PARAM", ...) for an unknown rule
/// or parameter or a value outside [min, max].
void setRuleParameter(Simulation& simulation, const std::string& rule, const std::string& parameter, float value);

}  // namespace kinvis
