#pragma once
// The particle system of Sec. IV: a fixed budget of particles on a Domain, the neighbour
// structure rebuilt each step, and the rule pipeline. Deterministic for a given seed on any
// number of threads.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kinvis/particles/domain.hpp"
#include "kinvis/particles/neighbor_grid.hpp"
#include "kinvis/particles/particle_set.hpp"
#include "kinvis/particles/rule.hpp"

namespace kinvis {

/// The default speed, world units per step, as a share of the domain's bounding-box diagonal.
inline constexpr float kDefaultSpeedPerDiagonal = 0.002f;

/// Settings of a Simulation that are not rule parameters.
struct SimulationOptions {
  size_t particles = 10000;  ///< the budget (constant)
  uint64_t seed = 1;
  float speed = 0;           ///< world units per step; <= 0: kDefaultSpeedPerDiagonal x the bounding-box diagonal
  float flockRadius = 2.5f;  ///< flocking / density radius, in mean spacings
  float repelRadius = 1.5f;  ///< repulsion radius, in mean spacings
  float lifetime = 400;      ///< mean lifetime in steps (uniform in [0.5, 1.5] x this); 0 = forever
};

/// The particle system.
class Simulation {
 public:
  /// Places `options.particles` particles uniformly on the domain. Rules start at their defaults,
  /// with pcd, flock, repel and density on and prefer off.
  Simulation(std::shared_ptr<const Domain> domain, SimulationOptions options);
  ~Simulation();

  /// Runs one step: neighbours, rules in order, move, density control.
  void step();

  /// The rule objects in application order; change `enabled` or parameters at any time.
  std::vector<std::unique_ptr<Rule>>& rules() { return rules_; }
  /// The rule with that name, or nullptr.
  Rule* rule(const std::string& name);
  /// Enables exactly the named rules (comma list; "none" = constraint only).
  void setEnabledRules(const std::vector<std::string>& names);

  /// Current particles (slots may be reordered by each step; use id to follow one).
  const ParticleSet& particles() const { return particles_; }
  /// Local frames at the current positions.
  const LocalFrames& frames() const { return frames_; }
  /// Neighbour sums at the current positions (refreshed by refreshNeighbors or a step).
  const NeighborSums& neighbors() const { return sums_; }
  /// Rebins and recomputes frames and neighbour sums for the current positions (for metrics).
  void refresh();
  /// Recomputes only the local frames for the current positions (cheap; for rendering).
  void refreshFrames();
  /// Mutable particles, for tests and tools that set up a state by hand (keep directions
  /// tangent and unit; call refresh() afterwards).
  ParticleSet& mutableParticles() { return particles_; }
  /// NeighborSums::density of a uniform distribution at this budget.
  float expectedDensity() const;

  /// Steps run so far.
  uint64_t stepCount() const { return step_; }
  /// Mean particle spacing sqrt(area / N), world units.
  float spacing() const { return spacing_; }
  /// World units moved per step.
  float speed() const { return speed_; }
  /// Sets the world units moved per step; throws ParameterError("speed") for more than the
  /// domain's bounding-box diagonal.
  void setSpeed(float speed);
  /// Sets the mean lifetime in steps (0 = forever) for the lifetime check and new particles.
  void setLifetime(float steps) { options_.lifetime = steps; }
  /// The options in force.
  const SimulationOptions& options() const { return options_; }
  /// The domain.
  const Domain& domain() const { return *domain_; }
  /// The domain, shared.
  const std::shared_ptr<const Domain>& sharedDomain() const { return domain_; }
  /// Swaps in another domain over the same bounds (e.g. the volume with an edited PTF) without
  /// a restart: particles the new domain admits keep their place, id, age and direction; the
  /// others are respawned at once at its spawn sites (uniformly by area, as at the start), so
  /// no step ever moves a particle on a level set the PTF no longer selects. The spacing follows
  /// the new area; the speed, rules and budget stay. `sites` are the new domain's spawn sites
  /// when already drawn (spawnSiteCount(budget) of them, e.g. on another thread); empty = drawn
  /// here. Returns the number of particles respawned.
  size_t setDomain(std::shared_ptr<const Domain> domain, std::vector<SpawnSite> sites = {});
  /// Spawn sites a simulation of `particles` draws from its domain.
  static size_t spawnSiteCount(size_t particles);
  /// Particles respawned by density control or lifetime over the whole run.
  uint64_t respawnCount() const { return respawns_; }
  /// The spawn sites (uniform by area over the domain), sorted by grid cell.
  const std::vector<SpawnSite>& spawnSites() const { return sites_; }
  /// |k1| at each spawn site (the same order), sampled on first use after a domain change.
  const std::vector<float>& siteCurvatures();
  /// The median |k1| over the domain by area (from the spawn sites): the unit of the density
  /// rule's curvature factor.
  float typicalCurvature();

  /// Extra removal weight per particle for density control (e.g. 0 inside the view, large
  /// outside; Sec. IV-D's visibility factor). Called with the world position; empty = 1.
  void setRemovalWeight(std::function<float(const Vec3f&)> weight) { removalWeight_ = std::move(weight); }
  /// Relative share of the budget wanted at a world position (e.g. 1 inside the view, 0 outside:
  /// Sec. VIII's zoom-aware budget); respawns go where the count falls short of it. Empty = 1.
  void setSpawnWeight(std::function<float(const Vec3f&)> weight) { spawnWeight_ = std::move(weight); }

 private:
  void bin();
  void computeNeighbors();
  void respawnMarked();
  void orientNewborns(const std::vector<uint32_t>& born);
  void indexSites();
  void configureGrid();
  void updateCurvatureWeights();
  float drawLifetime(Rng& rng) const;

  std::shared_ptr<const Domain> domain_;
  SimulationOptions options_;
  std::vector<std::unique_ptr<Rule>> rules_;
  ParticleSet particles_;
  LocalFrames frames_;
  NeighborSums sums_;
  NeighborGrid grid_;
  std::shared_ptr<const Sheets> sheets_;  // the domain's, at the grid's cell size
  float sheetsRadius_ = -1;
  std::vector<uint32_t> labels_;
  std::vector<uint8_t> respawn_;
  std::vector<SpawnSite> sites_;          // sorted by grid cell
  std::vector<uint64_t> siteCellKey_;     // grid key of each cell that has sites
  std::vector<uint32_t> siteCellStart_;   // sites of cell c: [start[c], start[c+1])
  std::vector<uint32_t> siteCellCount_;   // particles in each cell that has sites (scratch)
  std::vector<uint32_t> order_;
  // Sec. IV-D's curvature factor: |k1| per site, its median, and, for the density rule's current
  // strength (cached; < 0 = not computed), each site cell's sum of 1 / weight, the area mean of
  // 1 / weight, and the repulsion charge of each slot (empty = all 1).
  std::vector<float> siteCurvature_;
  float typicalCurvature_ = 0, curvatureStrength_ = -1, curvatureNorm_ = 1;
  std::vector<double> cellCurvatureShare_;
  std::vector<float> charge_;
  std::function<float(const Vec3f&)> removalWeight_, spawnWeight_;
  float spacing_ = 0, speed_ = 0;
  uint64_t step_ = 0, respawns_ = 0;
  uint32_t nextId_ = 0;
};

}  // namespace kinvis
