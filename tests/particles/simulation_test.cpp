// Invariants of the particle system: on the surface, constant speed, no NaN, constant budget,
// stable ids, determinism on any thread count, and surface-only neighbours.
#include <gtest/gtest.h>
#include <omp.h>

#include <map>
#include <set>

#include "sim_fixture.hpp"

namespace kinvis {
namespace {

using test::builtinDomain;
using test::makeSim;
using test::runFor;

TEST(Simulation, AllRulesKeepParticlesOnTheSurfaceAtConstantSpeed) {
  for (const char* spec : {"builtin:sphere", "builtin:torus", "builtin:cylinder", "builtin:plane"}) {
    SCOPED_TRACE(spec);
    auto sim = makeSim(spec, 2000, {"pcd", "flock", "repel", "density"});
    const SimulationMetrics m = runFor(*sim, 300);
    EXPECT_EQ(m.particles, 2000u);
    EXPECT_EQ(m.nanCount, 0u);
    EXPECT_LE(m.surfaceDistanceMaxRel, 1e-5);
    EXPECT_LE(m.speedError, 1e-5);
  }
}

TEST(Simulation, NoNanAfterAHundredThousandSteps) {
  auto sim = makeSim("builtin:sphere?n=8", 100, {"pcd", "flock", "repel", "density"});
  const SimulationMetrics m = runFor(*sim, 100000);
  EXPECT_EQ(m.nanCount, 0u);
  EXPECT_EQ(m.particles, 100u);
  EXPECT_LE(m.surfaceDistanceMaxRel, 1e-5);
}

TEST(Simulation, StepMovesEveryParticleBySpeed) {
  auto sim = makeSim("builtin:plane?n=32", 500, {"none"});
  std::map<uint32_t, Vec3f> before;
  for (size_t i = 0; i < sim->particles().size(); ++i)
    before[sim->particles().id[i]] = sim->particles().position(i);
  sim->step();
  int moved = 0;
  for (size_t i = 0; i < sim->particles().size(); ++i) {
    const float dist = (sim->particles().position(i) - before.at(sim->particles().id[i])).norm();
    // Straight on the plane, shorter only where the particle bounced off the border.
    EXPECT_LE(dist, sim->speed() * 1.0001f);
    moved += std::abs(dist - sim->speed()) < 1e-5f;
  }
  EXPECT_GT(moved, 480);
}

TEST(Simulation, IdsAreUniqueAndNeverReused) {
  auto sim = makeSim("builtin:sphere", 1000, {"density"}, 3, SimulationOptions{.lifetime = 20});
  std::set<uint32_t> seen(sim->particles().id.begin(), sim->particles().id.end());
  EXPECT_EQ(seen.size(), 1000u);
  uint32_t maxId = *seen.rbegin();
  for (int s = 0; s < 50; ++s) {
    sim->step();
    for (uint32_t id : sim->particles().id)
      if (!seen.count(id)) {
        EXPECT_GT(id, maxId);  // new particles get new ids
        seen.insert(id);
      }
    maxId = *seen.rbegin();
  }
  EXPECT_GT(sim->respawnCount(), 1000u);  // lifetimes of ~20 steps renewed everyone
}

std::vector<float> finalState(int threads, uint64_t seed) {
  omp_set_num_threads(threads);
  auto sim = makeSim("builtin:sphere", 3000, {"pcd", "flock", "repel", "density"}, seed);
  runFor(*sim, 100);
  omp_set_num_threads(omp_get_num_procs());
  const ParticleSet& p = sim->particles();
  std::vector<float> out;
  for (size_t i = 0; i < p.size(); ++i)
    out.insert(out.end(), {float(p.id[i]), p.px[i], p.py[i], p.pz[i], p.dx[i], p.dy[i], p.dz[i]});
  return out;
}

TEST(Simulation, NewbornsTakeTheLocalFlow) {
  // Sec. IV-C from the first frame: a reborn particle heads with the flock around its birthplace
  // (it used to start in a random direction: about 0 here).
  auto sim = makeSim("builtin:sphere", 3000, {"flock", "repel", "density"}, 1, SimulationOptions{.lifetime = 30});
  runFor(*sim, 150);
  const ParticleSet& p = sim->particles();
  const NeighborSums& s = sim->neighbors();
  double sum = 0;
  int newborns = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3f f(s.fx[i], s.fy[i], s.fz[i]);
    if (p.age[i] > 1 || !(f.norm() > 0)) continue;
    sum += p.direction(i).dot(f.normalized());
    ++newborns;
  }
  ASSERT_GT(newborns, 50);
  EXPECT_GT(sum / newborns, 0.8);
}

TEST(Simulation, NewbornsLandAwayFromTheirNeighbours) {
  // Reborn at the least crowded of a few sites in a cell short of particles: short lives (many
  // births) keep the spacing about as even as long ones.
  auto shortLived = makeSim("builtin:sphere", 3000, {"pcd", "flock", "repel", "density"}, 1,
                            SimulationOptions{.lifetime = 40});
  // 0.39 with the old respawn (any site of the cell, a random direction).
  EXPECT_LT(runFor(*shortLived, 300).nnDistanceCv, 0.27);
}

TEST(Simulation, SameSeedGivesIdenticalResultsOnOneAndTwoThreads) {
  const auto one = finalState(1, 7), two = finalState(2, 7);
  EXPECT_EQ(one, two);
  EXPECT_NE(one, finalState(2, 8));
}

TEST(Simulation, ThinSheetsAreNotNeighbours) {
  // Two parallel sheets much closer than the interaction radius: a particle's neighbours are only
  // those on its own sheet.
  auto sim = makeSim("builtin:sheets?gap=0.02&n=24", 2000, {"none"});
  ASSERT_GT(sim->options().flockRadius * sim->spacing(), 5 * 0.02f);
  ParticleSet& p = sim->mutableParticles();
  for (size_t i = 0; i < p.size(); ++i)
    if (p.pz[i] > 0) p.setDirection(i, Vec3f(1, 0, 0));
    else p.setDirection(i, Vec3f(0, 1, 0));
  sim->refresh();
  const NeighborSums& s = sim->neighbors();
  int withNeighbours = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (s.wsum[i] <= 0) continue;
    ++withNeighbours;
    const Vec3f f(s.fx[i], s.fy[i], s.fz[i]);
    if (p.pz[i] > 0) EXPECT_EQ(f.y(), 0.f);
    else EXPECT_EQ(f.x(), 0.f);
  }
  EXPECT_GT(withNeighbours, 1900);
}

TEST(Simulation, FlockingOnOneSheetDoesNotAlignTheOther) {
  auto sim = makeSim("builtin:sheets?gap=0.02&n=24", 2000, {"flock"});
  // Keep the upper sheet moving along +x by a strong preferred direction on it only.
  for (int s = 0; s < 150; ++s) {
    ParticleSet& p = sim->mutableParticles();
    for (size_t i = 0; i < p.size(); ++i)
      if (p.pz[i] > 0) p.setDirection(i, Vec3f(1, 0, 0));
    sim->step();
  }
  const ParticleSet& p = sim->particles();
  double lowerAlong = 0;
  int lower = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.pz[i] < 0) lowerAlong += p.dx[i], ++lower;
  ASSERT_GT(lower, 500);
  EXPECT_LT(std::abs(lowerAlong / lower), 0.5);  // coupled sheets would give ~1
}

TEST(Simulation, NonManifoldEdgesActAsBoundaries) {
  // Three square flaps sharing one edge (a "book"): the shared edge has three faces.
  TriMesh mesh;
  const int n = 12;
  auto add = [&](const Vec3f& across) {
    const int32_t base = mesh.vertexCount();
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        mesh.positions.push_back(Vec3f(0, 0, float(j) / n) + float(i) / n * across);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int32_t a = base + j * (n + 1) + i;
        mesh.triangles.push_back({a, a + 1, a + n + 2});
        mesh.triangles.push_back({a, a + n + 2, a + n + 1});
      }
  };
  add(Vec3f(1, 0, 0));
  add(Vec3f(0, 1, 0));
  add(Vec3f(-1, -1, 0).normalized());
  cleanMesh(mesh);
  auto domain = std::make_shared<SurfaceDomain>(std::move(mesh));
  EXPECT_GT(domain->topology().nonManifoldEdges, 0);
  Simulation sim(domain, SimulationOptions{.particles = 1500});
  const SimulationMetrics m = runFor(sim, 400);
  EXPECT_EQ(m.nanCount, 0u);
  EXPECT_LE(m.surfaceDistanceMaxRel, 1e-5);
}

}  // namespace
}  // namespace kinvis
