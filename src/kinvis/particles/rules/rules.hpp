#pragma once
// The rules of Sec. IV, one class per file in this directory.
#include <cmath>

#include "kinvis/particles/rule.hpp"

namespace kinvis {

/// Sec. IV-B, Eq. 2: D <- (1 - k c_m) D + k c_m C, C the first principal direction with its sign
/// chosen to agree with D, c_m the confidence (anisotropy) at the particle. With `fill` > 0
/// (beyond the paper, its Sec. IX limitation) the rest of the weight, k (1 - c_m) fill g_c, goes
/// to G, the smooth line field that agrees with C where it is defined and fills umbilic and flat
/// regions (mesh/line_field.hpp), g_c its coherence there.
class PcdRule final : public Rule {
 public:
  std::string name() const override { return "pcd"; }
  void apply(RuleContext& context) override;
  std::vector<RuleParam> params() override;
  float k = 0.15f;    ///< k_c, blend per step in [0, 1]
  float fill = 0.0f;  ///< weight of the filling line field where c_m is low, [0, 1] (0 = off)
};

/// Sec. IV-C, Eq. 3: D <- (1 - k) D + k F, F the distance-weighted mean direction of the
/// surface neighbours within the flocking radius.
class FlockRule final : public Rule {
 public:
  std::string name() const override { return "flock"; }
  void apply(RuleContext& context) override;
  std::vector<RuleParam> params() override;
  float k = 0.1f;  ///< k_f, blend per step in [0, 1]
};

/// Sec. IV-C, Eq. 4: D <- (1 - k) D + k P, P the preferred direction projected on the tangent
/// plane (so it fades where P is along the normal).
class PreferRule final : public Rule {
 public:
  PreferRule() { enabled = false; }
  std::string name() const override { return "prefer"; }
  void apply(RuleContext& context) override;
  std::vector<RuleParam> params() override;
  float k = 0.1f;                    ///< k_p, blend per step in [0, 1]
  float x = 0, y = 0, z = -1;        ///< P, world frame (normalized when applied); default: down
};

/// Sec. IV-D, magnetic repulsion: neighbours within the repulsion radius push with inverse-square
/// forces; the total (in units of the force at one mean spacing) is clamped, then turns D.
class RepelRule final : public Rule {
 public:
  std::string name() const override { return "repel"; }
  void apply(RuleContext& context) override;
  std::vector<RuleParam> params() override;
  float k = 0.08f;      ///< weight of the force against the unit direction, per step
  float clamp = 3.0f;   ///< largest total force, in forces at one mean spacing
};

/// Sec. IV-D, density control by lifetimes: each step a particle is removed with probability
/// proportional to its local density (scaled by curvature magnitude and the caller's visibility
/// weight), or when its lifetime ends; removed particles are reborn where the density was lowest.
/// With `curvature` > 0 the density of a particle is counted `curvatureWeight` times, and the
/// Simulation fills the surface towards the same weights (a share of the budget proportional to
/// area / weight, and repulsion charges proportional to the weight), so high |k1| holds fewer
/// particles: the paper's "further prune" (docs/particles.md).
class DensityRule final : public Rule {
 public:
  std::string name() const override { return "density"; }
  void apply(RuleContext& context) override;
  std::vector<RuleParam> params() override;
  /// (1 + |k1| / typical)^curvature: how many times a particle's density counts at curvature k1
  /// (`typical` = the domain's median |k1|; 1 when that is 0 or the factor is off).
  float curvatureWeight(float k1, float typical) const {
    return curvature > 0 && typical > 0 ? std::pow(1.f + std::abs(k1) / typical, curvature) : 1.f;
  }
  float rate = 0.004f;      ///< removal probability per step at the mean density
  float curvature = 0.0f;   ///< exponent of the curvature weight (0 = off; 2 = the documented strength)
  float exponent = 1.0f;    ///< removal ~ (density / mean)^exponent; 1 = proportional (the paper)
};

}  // namespace kinvis
