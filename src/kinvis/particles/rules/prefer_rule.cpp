#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {

void PreferRule::apply(RuleContext& ctx) {
  ParticleSet& p = ctx.particles;
  const Vec3f preferred = Vec3f(x, y, z).normalized();
  if (!preferred.allFinite()) return;
  const size_t n = p.size();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    const Vec3f normal = ctx.frames.normal(i);
    const Vec3f tangent = preferred - preferred.dot(normal) * normal;
    setTangentDirection(p, i, (1 - k) * p.direction(i) + k * tangent, normal);
  }
}

std::vector<RuleParam> PreferRule::params() {
  return {{"k", &k, 0, 1, "k_p: blend toward the preferred direction per step"},
          {"x", &x, -1, 1, "preferred direction, world x"},
          {"y", &y, -1, 1, "preferred direction, world y"},
          {"z", &z, -1, 1, "preferred direction, world z"}};
}

}  // namespace kinvis
