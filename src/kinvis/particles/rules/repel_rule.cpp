#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {

void RepelRule::apply(RuleContext& ctx) {
  ParticleSet& p = ctx.particles;
  const NeighborSums& s = ctx.neighbors;
  const size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    const Vec3f normal = ctx.frames.normal(i);
    Vec3f force(s.rx[i], s.ry[i], s.rz[i]);
    force -= force.dot(normal) * normal;
    const float magnitude = force.norm();
    if (!(magnitude > 0)) continue;
    if (magnitude > clamp) force *= clamp / magnitude;  // Sec. IV-D: clamp the total force
    setTangentDirection(p, i, p.direction(i) + k * force, normal);
  }
}

std::vector<RuleParam> RepelRule::params() {
  return {{"k", &k, 0, 1, "weight of the repulsive force against the direction, per step"},
          {"clamp", &clamp, 0.1f, 20, "largest total force, in forces at one mean spacing"}};
}

}  // namespace kinvis
