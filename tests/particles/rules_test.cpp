// Each rule of Sec. IV does what the paper says, measured with the DESIGN.md metrics against the
// same run without the rule.
#include <gtest/gtest.h>

#include <numbers>

#include "kinvis/core/error.hpp"
#include "kinvis/particles/rules/rules.hpp"
#include "sim_fixture.hpp"

namespace kinvis {
namespace {

using test::makeSim;
using test::runFor;

TEST(Rules, RandomDirectionsGiveTwoOverPiAlignment) {
  auto sim = makeSim("builtin:torus", 3000, {"none"});
  const SimulationMetrics m = runFor(*sim, 50);
  EXPECT_GT(m.pcdSamples, 1000u);
  EXPECT_NEAR(m.pcdAlignment, 2 / std::numbers::pi, 0.03);
}

TEST(Rules, PcdAlignsParticlesWithTheFirstPrincipalDirectionOnATorus) {
  auto sim = makeSim("builtin:torus", 3000, {"pcd"});
  const SimulationMetrics m = runFor(*sim, 200);
  EXPECT_GE(m.pcdAlignment, 0.95);
}

TEST(Rules, FlockingMakesNeighboursMoveTogether) {
  auto random = makeSim("builtin:sphere", 3000, {"none"});
  const SimulationMetrics before = runFor(*random, 100);
  EXPECT_NEAR(before.directionConsistency, 0.0, 0.1);
  auto flock = makeSim("builtin:sphere", 3000, {"flock"});
  const SimulationMetrics after = runFor(*flock, 200);
  EXPECT_GE(after.directionConsistency, 0.8);
}

TEST(Rules, RepulsionEvensOutSpacing) {
  auto sim = makeSim("builtin:sphere", 3000, {"repel"});
  const SimulationMetrics random = measure(*sim);
  EXPECT_NEAR(random.nnDistanceCv, 0.52, 0.06);  // uniform random placement
  const SimulationMetrics repelled = runFor(*sim, 300);
  EXPECT_LT(repelled.nnDistanceCv, 0.44);
}

TEST(Rules, PcdAccumulatesParticlesAndDensityControlUndoesIt) {
  auto pcdOnly = makeSim("builtin:sphere", 3000, {"pcd"});
  const SimulationMetrics clumped = runFor(*pcdOnly, 800);
  EXPECT_GT(clumped.nnDistanceCv, 0.7);  // well above random placement's 0.52
  auto controlled = makeSim("builtin:sphere", 3000, {"pcd", "density"});
  const SimulationMetrics even = runFor(*controlled, 800);
  EXPECT_LT(even.nnDistanceCv, 0.65 * clumped.nnDistanceCv);
  EXPECT_GT(controlled->respawnCount(), 0u);
}

TEST(Rules, PreferredDirectionMakesParticlesFlowDown) {
  auto sim = makeSim("builtin:sphere", 2000, {"prefer"});
  const SimulationMetrics m = runFor(*sim, 150);
  (void)m;
  const ParticleSet& p = sim->particles();
  const LocalFrames& fr = sim->frames();
  double sum = 0;
  int count = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3f n = fr.normal(i);
    const Vec3f down = Vec3f(0, 0, -1) - Vec3f(0, 0, -1).dot(n) * n;
    if (down.norm() < 0.5f) continue;  // near the poles "down" is not a tangent direction
    sum += p.direction(i).dot(down.normalized());
    ++count;
  }
  ASSERT_GT(count, 500);
  EXPECT_GT(sum / count, 0.9);
}

TEST(Rules, MeanDirectionAlongAnAxisIsZeroForRandomFlowAndHighWithPrefer) {
  auto random = makeSim("builtin:sphere", 3000, {"none"});
  runFor(*random, 20);
  EXPECT_NEAR(meanDirectionAlong(random->particles(), Vec3f(0, 0, -1)), 0.0, 0.05);
  auto down = makeSim("builtin:sphere", 3000, {"prefer"});
  runFor(*down, 150);
  // Each d is about the projected -z, so d . (-z) = sin(polar angle): pi/4 over an even spread,
  // less as particles pile up at the lower pole; the axis is normalized and its sign counts.
  const double along = meanDirectionAlong(down->particles(), Vec3f(0, 0, -1));
  EXPECT_GT(along, 0.35);
  EXPECT_LT(along, 0.8);
  EXPECT_NEAR(meanDirectionAlong(down->particles(), Vec3f(0, 0, -2)), along, 1e-6);
  EXPECT_NEAR(meanDirectionAlong(down->particles(), Vec3f(0, 0, 1)), -along, 1e-6);
}

TEST(Rules, VisibilityWeightsMoveTheBudgetWhereItIsWanted) {
  // Visibility (Sec. IV-D, VIII): particles in the upper half are pruned and the budget is wanted
  // in the lower half only, so the particles move there.
  auto sim = makeSim("builtin:sphere", 3000, {"density"});
  sim->setRemovalWeight([](const Vec3f& p) { return p.z() > 0 ? 20.f : 0.f; });
  sim->setSpawnWeight([](const Vec3f& p) { return p.z() > 0 ? 0.f : 1.f; });
  runFor(*sim, 300);
  int upper = 0;
  for (size_t i = 0; i < sim->particles().size(); ++i) upper += sim->particles().pz[i] > 0;
  EXPECT_LT(upper, 0.3 * 3000);
}

TEST(Rules, UnknownRuleNameIsAnInputError) {
  auto sim = makeSim("builtin:sphere", 100, {"none"});
  EXPECT_THROW(sim->setEnabledRules({"pcd", "flok"}), InputError);
}

}  // namespace
}  // namespace kinvis
