#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {

void FlockRule::apply(RuleContext& ctx) {
  ParticleSet& p = ctx.particles;
  const NeighborSums& s = ctx.neighbors;
  const size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    if (s.wsum[i] <= 0) continue;  // no neighbours: nothing to match
    const Vec3f f = Vec3f(s.fx[i], s.fy[i], s.fz[i]) / s.wsum[i];
    setTangentDirection(p, i, (1 - k) * p.direction(i) + k * f, ctx.frames.normal(i));
  }
}

std::vector<RuleParam> FlockRule::params() {
  return {{"k", &k, 0, 1, "k_f: blend toward the neighbours' mean direction per step"}};
}

}  // namespace kinvis
