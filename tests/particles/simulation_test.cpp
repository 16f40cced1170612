// Invariants of the particle system: on the surface, constant speed, no NaN, constant budget,
// stable ids, determinism on any thread count, and surface-only neighbours.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <thread>
#include <unordered_map>

#include "kinvis/core/error.hpp"
#include "kinvis/core/parallel.hpp"
#include "sim_fixture.hpp"

namespace kinvis {
namespace {

using test::builtinDomain;
using test::makeSim;
using test::runFor;

// The closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3d closestOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Distance from p to the nearest of all the mesh's triangles: by brute force, knowing nothing of
// the particle's own triangle or the simulation's bookkeeping.
double distanceToMesh(const TriMesh& mesh, const Vec3f& pf) {
  const Vec3d p = pf.cast<double>();
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(),
                c = mesh.positions[t[2]].cast<double>();
    // Cheap reject: the triangle's bounding sphere is farther than the best so far.
    const Vec3d centre = (a + b + c) / 3;
    const double radius = std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()});
    if ((p - centre).norm() - radius >= best) continue;
    best = std::min(best, (p - closestOnTriangle(p, a, b, c)).norm());
  }
  return best;
}

TEST(Simulation, AllRulesKeepParticlesOnTheSurfaceAtConstantSpeed) {
  for (const char* spec : {"builtin:sphere", "builtin:torus", "builtin:cylinder", "builtin:plane"}) {
    SCOPED_TRACE(spec);
    auto sim = makeSim(spec, 2000, {"pcd", "flock", "repel", "density"});
    const TriMesh& mesh = builtinDomain(spec)->mesh();
    const double diagonal = mesh.bounds().diagonal(), speed = sim->speed();
    ASSERT_GT(speed, 0);
    // Every step, each particle that was there before moved a chord of at most the speed, and of
    // the speed up to the surface's bending (a geodesic step over folded faces), except where it
    // bounced off a border.
    size_t chords = 0, fullChords = 0;
    double longest = 0;
    for (int s = 1; s <= 300; ++s) {
      std::unordered_map<uint32_t, Vec3f> before;
      before.reserve(sim->particles().size());
      for (size_t i = 0; i < sim->particles().size(); ++i)
        before[sim->particles().id[i]] = sim->particles().position(i);
      sim->step();
      const ParticleSet& p = sim->particles();
      for (size_t i = 0; i < p.size(); ++i) {
        const auto was = before.find(p.id[i]);
        if (was == before.end()) continue;  // respawned: a new particle
        const double chord = (p.position(i) - was->second).cast<double>().norm();
        longest = std::max(longest, chord);
        ++chords;
        fullChords += chord >= 0.99 * speed;
      }
      if (s % 150 == 0) {
        // On the mesh's surface, measured against every triangle.
        double farthest = 0;
        for (size_t i = 0; i < p.size(); ++i) {
          ASSERT_TRUE(p.position(i).allFinite());
          farthest = std::max(farthest, distanceToMesh(mesh, p.position(i)));
        }
        EXPECT_LE(farthest / diagonal, 1e-5) << "step " << s;
      }
    }
    EXPECT_GT(chords, 2000u * 250);
    EXPECT_LE(longest, speed * (1 + 1e-4));
    EXPECT_GT(double(fullChords), 0.99 * double(chords)) << fullChords << " of " << chords;
    const SimulationMetrics m = measure(*sim);
    EXPECT_EQ(m.particles, 2000u);
    EXPECT_EQ(m.nanCount, 0u);
    EXPECT_LE(m.speedError, 1e-5);  // unit direction vectors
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

TEST(Simulation, ASpeedBeyondTheShapeIsRefused) {
  // The plane of size 2 is 2.83 across: a step of 1e30 walked it round and round, slowly.
  SimulationOptions options;
  options.speed = 1e30f;
  EXPECT_THROW(makeSim("builtin:plane?n=32", 100, {"none"}, 1, options), ParameterError);
  options.speed = 2.8f;
  auto sim = makeSim("builtin:plane?n=32", 100, {"none"}, 1, options);
  EXPECT_FLOAT_EQ(sim->speed(), 2.8f);
  EXPECT_THROW(sim->setSpeed(3.f), ParameterError);
  EXPECT_FLOAT_EQ(sim->speed(), 2.8f);  // unchanged
  sim->setSpeed(0.01f);
  EXPECT_FLOAT_EQ(sim->speed(), 0.01f);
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

// Enough particles for the loops to run in parallel (kParallelMin).
constexpr size_t kThreadTestParticles = kParallelMin + 1000;

std::vector<float> finalState(int threads, uint64_t seed) {
  omp_set_num_threads(threads);
  auto sim = makeSim("builtin:sphere", kThreadTestParticles, {"pcd", "flock", "repel", "density"}, seed);
  runFor(*sim, 40);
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
  static_assert(kThreadTestParticles >= kParallelMin);
  // The two-thread run really has two threads in its loops (a parallel region of the size the
  // simulation's loops use).
  omp_set_num_threads(2);
  int team = 0;
#pragma omp parallel if (kThreadTestParticles >= kParallelMin)
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(team, 2);
  const auto one = finalState(1, 7), two = finalState(2, 7);
  ASSERT_EQ(one.size(), 7 * kThreadTestParticles);
  EXPECT_EQ(one, two);
  EXPECT_NE(one, finalState(2, 8));
}

// One domain shared by two simulations with different interaction radii (different particle
// counts), stepped at the same time on two threads, gives each exactly what it gives alone: the
// domain holds no state that one simulation's step changes under the other.
TEST(Simulation, TwoSimulationsShareOneDomainAcrossThreads) {
  const auto domain = builtinDomain("builtin:sheets?gap=0.02&n=24");
  auto state = [](const Simulation& sim) {
    const ParticleSet& p = sim.particles();
    std::vector<float> out;
    for (size_t i = 0; i < p.size(); ++i) out.insert(out.end(), {p.px[i], p.py[i], p.pz[i], p.dx[i]});
    return out;
  };
  auto make = [&](size_t particles) {
    SimulationOptions options;
    options.particles = particles;
    options.seed = 3;
    return std::make_unique<Simulation>(domain, options);
  };
  constexpr int kSteps = 40;
  auto alone = [&](size_t particles) {
    auto sim = make(particles);
    for (int s = 0; s < kSteps; ++s) sim->step();
    return state(*sim);
  };
  const auto fewAlone = alone(400), manyAlone = alone(3000);
  auto few = make(400), many = make(3000);
  ASSERT_NE(few->spacing(), many->spacing());
  std::thread other([&] {
    for (int s = 0; s < kSteps; ++s) many->step();
  });
  for (int s = 0; s < kSteps; ++s) few->step();
  other.join();
  EXPECT_EQ(state(*few), fewAlone);
  EXPECT_EQ(state(*many), manyAlone);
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
