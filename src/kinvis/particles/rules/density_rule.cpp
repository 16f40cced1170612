#include "kinvis/core/parallel.hpp"
#include <cmath>

#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {

void DensityRule::apply(RuleContext& ctx) {
  const ParticleSet& p = ctx.particles;
  const size_t n = p.size();
  const float invExpected = 1.f / ctx.expectedDensity;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    if (ctx.lifetime > 0 && p.age[i] >= p.lifetime[i]) {
      ctx.respawn[i] = 1;
      continue;
    }
    float weight = std::pow(ctx.neighbors.density[i] * invExpected, exponent);
    if (curvature > 0) weight *= curvatureWeight(ctx.frames.k1[i], ctx.typicalCurvature) * ctx.curvatureNorm;
    if (ctx.removalWeight) weight *= ctx.removalWeight(p.position(i));
    // One draw per particle and step, keyed by its id: independent of slot order and threads.
    Rng rng(ctx.seed, p.id[i], ctx.step * 2 + 1);
    if (rng.uniform() < rate * weight) ctx.respawn[i] = 1;
  }
}

std::vector<RuleParam> DensityRule::params() {
  return {{"rate", &rate, 0, 0.1f, "removal probability per step at the mean density"},
          {"curvature", &curvature, 0, 4, "density counted (1 + |k1| / median |k1|)^this times: fewer particles where curved"},
          {"exponent", &exponent, 0.5f, 4, "removal grows as (density / mean)^exponent"}};
}

}  // namespace kinvis
