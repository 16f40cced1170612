// Looped sequences (Sec. V-A, Fig. 12): the seam between the last and first frame is no different
// from any other transition, every frame holds about the budget, and density levels nest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <map>
#include <set>

#include "kinvis/bake/loop.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/particles/surface_domain.hpp"

namespace kinvis {
namespace {

LoopedSequence sphereLoop(int frames, size_t particles, int stepsPerFrame = 1) {
  static auto domain = std::make_shared<SurfaceDomain>(makeBuiltinMesh(parseBuiltinSpec("builtin:sphere")));
  LoopOptions options;
  options.frames = frames;
  options.stepsPerFrame = stepsPerFrame;
  options.warmupSteps = 60;
  SimulationOptions sim;
  sim.particles = particles;
  sim.lifetime = maxLoopLifetime(options);
  Simulation simulation(domain, sim);
  return recordLoop(simulation, options);
}

TEST(Loop, SeamLooksLikeAnyOtherTransition) {
  const int T = 32;
  const LoopedSequence loop = sphereLoop(T, 3000);
  ASSERT_EQ(loop.frames, T);
  double churn = 0, move = 0, maxMove = 0;
  for (int f = 0; f + 1 < T; ++f) {
    const LoopTransition t = loopTransition(loop, f);
    churn += double(t.born + t.died) / double(T - 1);
    move += t.meanMove / double(T - 1);
    maxMove = std::max(maxMove, t.maxMove);
  }
  const LoopTransition seam = loopTransition(loop, T - 1);
  // Births and deaths at the seam: like the others (Poisson noise), not a whole population.
  EXPECT_LT(double(seam.born + seam.died), 2.0 * churn + 30.0);
  EXPECT_GT(seam.persisting, size_t(0.9 * double(loop.frameSize(T - 1))));
  // Particles that cross the seam move one ordinary step.
  EXPECT_NEAR(seam.meanMove, move, 0.05 * move);
  EXPECT_LE(seam.maxMove, maxMove * 1.001);
}

TEST(Loop, EveryFrameHoldsAboutTheBudget) {
  const LoopedSequence loop = sphereLoop(24, 2000);
  for (int f = 0; f < loop.frames; ++f) {
    EXPECT_NEAR(double(loop.frameSize(f)), 2000.0, 2000.0 * 0.08) << "frame " << f;
  }
}

TEST(Loop, EachParticleAppearsAtMostOncePerFrameWithConsecutiveAges) {
  const LoopedSequence loop = sphereLoop(20, 1500);
  std::map<uint32_t, std::vector<float>> ages;  // id -> age at each loop frame it appears in
  for (int f = 0; f < loop.frames; ++f) {
    std::set<uint32_t> seen;
    for (size_t i = 0; i < loop.frameSize(f); ++i) {
      const LoopSample& s = loop.frame(f)[i];
      EXPECT_TRUE(seen.insert(s.id).second);
      EXPECT_GE(s.age, 0.0f);
      EXPECT_LT(s.age, float(loop.frames));
      ages[s.id].push_back(s.age);
    }
  }
  EXPECT_EQ(ages.size(), loop.particleCount);
  for (auto& [id, a] : ages) {  // a life never exceeds the loop, so its ages are distinct
    std::sort(a.begin(), a.end());
    EXPECT_TRUE(std::adjacent_find(a.begin(), a.end()) == a.end()) << "id " << id;
    EXPECT_LE(a.back() - a.front() + 1, float(a.size()) + 0.5f) << "id " << id;
  }
}

TEST(Loop, RejectsLifetimesLongerThanTheLoop) {
  auto domain = std::make_shared<SurfaceDomain>(makeBuiltinMesh(parseBuiltinSpec("builtin:sphere")));
  LoopOptions options;
  options.frames = 16;
  SimulationOptions sim;
  sim.particles = 200;
  sim.lifetime = 400;
  Simulation tooLong(domain, sim);
  EXPECT_THROW(recordLoop(tooLong, options), std::invalid_argument);
  sim.lifetime = 0;  // immortal particles cannot loop
  Simulation forever(domain, sim);
  EXPECT_THROW(recordLoop(forever, options), std::invalid_argument);
}

TEST(LevelRank, LevelsNestAndHaveTheirDensity) {
  const int n = 200000;
  for (int level = 0; level < 5; ++level) {
    int kept = 0, keptAndInPrevious = 0;
    for (uint32_t id = 0; id < uint32_t(n); ++id) {
      const float r = levelRank(id);
      ASSERT_GE(r, 0.0f);
      ASSERT_LT(r, 1.0f);
      if (r < levelDensity(level)) {
        ++kept;
        if (level == 0 || r < levelDensity(level - 1)) ++keptAndInPrevious;
      }
    }
    EXPECT_EQ(kept, keptAndInPrevious);  // a subset of the previous level
    EXPECT_NEAR(double(kept) / n, levelDensity(level), 0.01);
  }
}

}  // namespace
}  // namespace kinvis
