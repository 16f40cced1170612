#pragma once
// Helpers for particle tests: builtin domains (built once per process) and short runs.
#include <map>
#include <memory>
#include <string>

#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/particles/metrics.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/surface_domain.hpp"

namespace kinvis::test {

/// The SurfaceDomain of a builtin mesh spec such as "builtin:torus?n=64", cached.
inline std::shared_ptr<const SurfaceDomain> builtinDomain(const std::string& spec) {
  static std::map<std::string, std::shared_ptr<const SurfaceDomain>> cache;
  auto& slot = cache[spec];
  if (!slot) slot = std::make_shared<SurfaceDomain>(makeBuiltinMesh(parseBuiltinSpec(spec)));
  return slot;
}

/// A simulation with exactly the named rules enabled ("none" for the constraint only).
inline std::unique_ptr<Simulation> makeSim(const std::string& spec, size_t particles,
                                           const std::vector<std::string>& rules, uint64_t seed = 1,
                                           SimulationOptions options = {}) {
  options.particles = particles;
  options.seed = seed;
  auto sim = std::make_unique<Simulation>(builtinDomain(spec), options);
  sim->setEnabledRules(rules);
  return sim;
}

/// Runs `steps` steps and measures.
inline SimulationMetrics runFor(Simulation& sim, int steps) {
  for (int s = 0; s < steps; ++s) sim.step();
  return measure(sim);
}

}  // namespace kinvis::test
