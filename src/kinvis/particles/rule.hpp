#pragma once
// A motion rule of Sec. IV: a small object with named parameters and one apply over all particles.
// The Simulation runs the enabled rules in the paper's order; the list is data, so rules can be
// switched and tuned while the simulation runs.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kinvis/particles/domain.hpp"
#include "kinvis/particles/particle_set.hpp"

namespace kinvis {

/// Sums over each particle's surface neighbours, computed once per step for all rules.
struct NeighborSums {
  std::vector<float> fx, fy, fz;  ///< sum of w_j * d_j, w_j = 1 - r_ij / R_flock (Eq. 3's F, unnormalized)
  std::vector<float> wsum;        ///< sum of w_j (flocking weights)
  std::vector<float> rx, ry, rz;  ///< sum of -s^2 q_j (p_j - p_i) / r_ij^3 over r_ij < R_repel (s = spacing, q_j the charge: 1 unless density.curvature > 0)
  std::vector<float> density;     ///< sum of (1 - r^2/R^2)^2 over neighbours within R_flock, self excluded
  std::vector<float> nearest;     ///< distance to the nearest surface neighbour (inf if none)

  /// Resizes every array to n entries.
  void resize(size_t n);
};

/// Everything a rule may read in one step. Directions are updated in place in `particles`.
struct RuleContext {
  ParticleSet& particles;
  const LocalFrames& frames;
  const NeighborSums& neighbors;
  const Domain& domain;
  float spacing;       ///< mean particle spacing sqrt(area / N), world units
  uint64_t step;       ///< step number, for random draws
  uint64_t seed;       ///< the simulation seed
  float expectedDensity;  ///< NeighborSums::density of a uniform distribution at this budget
  float lifetime;         ///< mean lifetime in steps (0 = forever)
  std::vector<uint8_t>& respawn;  ///< set to 1 to respawn a slot at the end of the step
  const std::function<float(const Vec3f&)>& removalWeight;  ///< may be empty (= 1)
  /// Median |k1| over the domain by area (Simulation::typicalCurvature); 0 when not measured.
  float typicalCurvature = 0;
  /// Area mean of 1 / (density rule's curvature weight): removal is scaled by weight x this, so a
  /// particle at its curvature-weighted target density is removed at `rate` (1 when off).
  float curvatureNorm = 1;
};

/// Sets slot i's direction to d projected on the tangent plane of normal n, unit length; keeps
/// the old direction if the projection vanishes. Inline: every rule calls it once per particle.
inline void setTangentDirection(ParticleSet& particles, size_t i, Vec3f d, const Vec3f& n) {
  d -= d.dot(n) * n;
  const float len = d.norm();
  if (len > 1e-12f) particles.setDirection(i, d / len);
}

/// One tunable number of a rule, for the command line, presets and the viewer panel.
struct RuleParam {
  std::string name;         ///< e.g. "k" (the rule's weight); the option is "<rule>.<name>"
  float* value;             ///< the live value
  float min, max;           ///< sensible range for sliders and validation
  std::string description;  ///< one line with units
};

/// Base class of the rules in rules/.
class Rule {
 public:
  virtual ~Rule() = default;
  /// Short name used in --rules and presets: pcd, flock, prefer, repel, density.
  virtual std::string name() const = 0;
  /// Updates particle directions (and, for density control, marks particles for respawn).
  virtual void apply(RuleContext& context) = 0;
  /// The rule's tunable parameters.
  virtual std::vector<RuleParam> params() = 0;
  /// Whether the rule is on.
  bool enabled = true;
};

/// Makes a rule by name with default parameters; nullptr for an unknown name.
std::unique_ptr<Rule> makeRule(const std::string& name);
/// Names of every known rule, in the paper's order (the order they are applied).
const std::vector<std::string>& ruleNames();

}  // namespace kinvis
