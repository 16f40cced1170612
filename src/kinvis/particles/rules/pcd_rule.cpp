#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {

void PcdRule::apply(RuleContext& ctx) {
  ParticleSet& p = ctx.particles;
  const LocalFrames& fr = ctx.frames;
  const size_t n = p.size();
  const bool guided = fill > 0 && fr.guide.size() == n;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    const Vec3f d = p.direction(i);
    Vec3f c = fr.pcd(i);
    if (c.dot(d) < 0) c = -c;  // a principal direction is the same forward and backward
    const float w = k * fr.anisotropy[i];
    Vec3f blended = (1 - w) * d + w * c;
    if (guided) {
      Vec3f g = fr.guideDirection(i);
      if (g.dot(d) < 0) g = -g;
      const float wg = k * fill * (1 - fr.anisotropy[i]) * fr.guide[i];
      blended += wg * (g - d);
    }
    setTangentDirection(p, i, blended, fr.normal(i));
  }
}

std::vector<RuleParam> PcdRule::params() {
  return {{"k", &k, 0, 1, "k_c: blend toward the first principal direction per step"},
          {"fill", &fill, 0, 1, "follow a smooth line field where the principal direction is undefined (0 = off)"}};
}

}  // namespace kinvis
