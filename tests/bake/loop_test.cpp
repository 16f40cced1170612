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
#include "kinvis/core/rng.hpp"
#include "kinvis/particles/metrics.hpp"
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

TEST(Loop, BakedTracksAreAsCoherentAsTheLiveSimulation) {
  // Loop lifetimes must fit in the loop, so every baked particle is young. Born in a random
  // direction, the tracks were incoherent (0.26 here against 0.78 live; issue 15). Newborns now
  // take the local flow at the least crowded of a few sites, so the default 64-frame loop is
  // within 0.05 of the live simulation of the same scene over the same steps.
  static auto domain = std::make_shared<SurfaceDomain>(makeBuiltinMesh(parseBuiltinSpec("builtin:sphere")));
  for (uint64_t seed : {1, 2}) {
    SCOPED_TRACE(seed);
    LoopOptions options;  // the bake's defaults: 64 frames, 1 step per frame, 200 warm-up steps
    SimulationOptions sim;
    sim.particles = 3000;
    sim.seed = seed;
    sim.lifetime = maxLoopLifetime(options);
    Simulation baked(domain, sim);
    const LoopedSequence loop = recordLoop(baked, options);
    const double bakedConsistency = loopDirectionConsistency(loop, sim.flockRadius * baked.spacing());

    sim.lifetime = SimulationOptions{}.lifetime;
    Simulation live(domain, sim);
    for (int s = 0; s < options.warmupSteps; ++s) live.step();
    double liveConsistency = 0;
    int snapshots = 0;
    for (int s = 0; s < 2 * options.frames; ++s) {  // one snapshot is noisy: flocks merge and part
      live.step();
      if (s % 8 == 7) liveConsistency += measure(live).directionConsistency, ++snapshots;
    }
    liveConsistency /= snapshots;
    EXPECT_GT(liveConsistency, 0.7);
    EXPECT_NEAR(bakedConsistency, liveConsistency, 0.05);
  }
}

TEST(Loop, DirectionConsistencyOfAFrame) {
  // One flow: 1; random directions: about 0; opposite normals are not neighbours.
  LoopedSequence loop;
  loop.frames = 1;
  Rng rng(7, 0);
  for (int i = 0; i < 2000; ++i) {
    const float x = rng.uniform(), y = rng.uniform();
    const float a = 6.2831853f * rng.uniform();
    loop.samples.push_back({x, y, 0, 1, 0, 0, 0, 0, 1, -1, 0, 0, 0, uint32_t(i), 0});
    loop.samples.push_back({x, y, 0.001f, std::cos(a), std::sin(a), 0, 0, 0, -1, -1, 0, 0, 0, uint32_t(5000 + i), 0});
  }
  loop.frameStart = {0, uint32_t(loop.samples.size())};
  // Half the samples (normal +z) all head +x; the other half (normal -z) are random.
  const double c = loopDirectionConsistency(loop, 0, 0.05f);
  EXPECT_NEAR(c, 0.5, 0.05);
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
