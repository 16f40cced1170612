#pragma once
// The rules of Sec. IV, one class per file in this directory.
#include "kinvis/particles/rule.hpp"

namespace kinvis {

/// Sec. IV-B, Eq. 2: D <- (1 - k c_m) D + k c_m C, C the first principal direction with its sign
/// chosen to agree with D, c_m the confidence (anisotropy) at the particle.
class PcdRule final : public Rule {
 public:
  std::string name() const override { return "pcd"; }
  void apply(RuleContext& context) override;
  std::vector<RuleParam> params() override;
  float k = 0.15f;  ///< k_c, blend per step in [0, 1]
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
class DensityRule final : public Rule {
 public:
  std::string name() const override { return "density"; }
  void apply(RuleContext& context) override;
  std::vector<RuleParam> params() override;
  float rate = 0.004f;      ///< removal probability per step at the mean density
  float curvature = 0.0f;   ///< extra weight per unit of |k1| x spacing (0 = off)
  float exponent = 1.0f;    ///< removal ~ (density / mean)^exponent; 1 = proportional (the paper)
};

}  // namespace kinvis
