#include "kinvis/api/simulation_setup.hpp"

#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {
namespace {

std::string rangeText(float lo, float hi) {
  char text[96];
  std::snprintf(text, sizeof text, "[%g, %g]", double(lo), double(hi));
  return text;
}

void setWeight(Simulation& sim, const std::string& rule, float value) {
  setRuleParameter(sim, rule, "k", value);
  sim.rule(rule)->enabled = true;
}

}  // namespace

void setRuleParameter(Simulation& sim, const std::string& ruleName, const std::string& parameter, float value) {
  const std::string name = ruleName + "." + parameter;
  Rule* rule = sim.rule(ruleName);
  if (!rule) {
    std::string known;
    for (const auto& r : sim.rules()) known += (known.empty() ? "" : ", ") + r->name();
    throw ParameterError(name, "", "unknown rule '" + ruleName + "'; expected one of " + known);
  }
  std::string known;
  for (RuleParam& p : rule->params()) {
    known += (known.empty() ? "" : ", ") + p.name;
    if (p.name != parameter) continue;
    if (!std::isfinite(value) || value < p.min || value > p.max) {
      char shown[32];
      std::snprintf(shown, sizeof shown, "%g", double(value));
      throw ParameterError(name, "", std::string(shown) + " is out of range " + rangeText(p.min, p.max));
    }
    *p.value = value;
    return;
  }
  throw ParameterError(name, "", "rule '" + ruleName + "' has no parameter '" + parameter + "'; it has " + known);
}

std::unique_ptr<Simulation> makeSimulation(const SimulationSetup& setup, std::shared_ptr<const Domain> domain) {
  SimulationOptions options = setup.options;
  if (options.particles == 0) options.particles = kDefaultParticleBudget;
  auto sim = std::make_unique<Simulation>(std::move(domain), options);
  const RuleSetup& r = setup.rules;
  // Sec. IV-C's water running down the shape: "down" is down the screen, not a fixed world axis.
  auto* prefer = static_cast<PreferRule*>(sim->rule("prefer"));
  prefer->x = setup.down.x(), prefer->y = setup.down.y(), prefer->z = setup.down.z();
  if (r.enabled) {
    std::vector<std::string> names = *r.enabled;
    if (names.empty()) names = {"none"};
    sim->setEnabledRules(names);
  }
  if (r.pcd) setWeight(*sim, "pcd", *r.pcd);
  if (r.flock) setWeight(*sim, "flock", *r.flock);
  if (r.repel) setWeight(*sim, "repel", *r.repel);
  if (r.prefer) {
    if (r.prefer->direction) {
      const Vec3f d = *r.prefer->direction;
      if (!d.allFinite() || !(d.norm() > 0))
        throw ParameterError("prefer", "", "the preferred direction must be finite and not zero");
      prefer->x = d.x(), prefer->y = d.y(), prefer->z = d.z();
    }
    if (r.prefer->k) {
      const float k = *r.prefer->k;
      if (!(k >= 0 && k <= 1)) throw ParameterError("prefer", "", "K must be in [0, 1]");
      prefer->k = k;
    }
    prefer->enabled = true;
  }
  if (r.density) sim->rule("density")->enabled = *r.density;
  for (const RuleParameterValue& p : r.parameters) setRuleParameter(*sim, p.rule, p.parameter, p.value);
  return sim;
}

}  // namespace kinvis
