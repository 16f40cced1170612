// The neighbour grid against brute force: every particle's block holds exactly the particles of
// the 27 cells around it, cells are sorted and unique, and slots of one cell keep their order.
#include "kinvis/particles/neighbor_grid.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "kinvis/core/rng.hpp"

namespace kinvis {
namespace {

struct Points {
  std::vector<float> x, y, z;
  size_t size() const { return x.size(); }
};

// Clusters of points plus a uniform scatter, some of them outside the configured bounds.
Points scatteredPoints(size_t n, uint64_t seed) {
  Points p;
  Rng rng(seed);
  for (size_t i = 0; i < n; ++i) {
    float px, py, pz;
    if (i % 3 == 0) {  // a dense cluster
      px = 0.3f + 0.05f * float(rng.normal()), py = -0.2f + 0.05f * float(rng.normal()),
      pz = 0.1f + 0.05f * float(rng.normal());
    } else {  // uniform over a box a little larger than the bounds
      px = 2.4f * rng.uniform() - 1.2f, py = 2.4f * rng.uniform() - 1.2f, pz = 2.4f * rng.uniform() - 1.2f;
    }
    p.x.push_back(px), p.y.push_back(py), p.z.push_back(pz);
  }
  return p;
}

// Integer cell coordinates of a point, the way the grid defines them.
std::array<int64_t, 3> cellOf(const NeighborGrid& grid, const Box3& bounds, float x, float y, float z) {
  const Vec3f origin = bounds.lo - Vec3f::Constant(grid.cellSize());
  return {int64_t(std::floor((x - origin.x()) / grid.cellSize())),
          int64_t(std::floor((y - origin.y()) / grid.cellSize())),
          int64_t(std::floor((z - origin.z()) / grid.cellSize()))};
}

TEST(NeighborGrid, EveryBlockHoldsExactlyTheParticlesOfTheTwentySevenCellsAround) {
  const Box3 bounds{Vec3f(-1, -1, -1), Vec3f(1, 1, 1)};
  const Points p = scatteredPoints(6000, 3);
  NeighborGrid grid;
  grid.configure(bounds, 0.1f);
  std::vector<uint32_t> order;
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), order);
  ASSERT_EQ(order.size(), p.size());

  // A permutation; slot k holds old particle order[k].
  std::vector<uint32_t> sorted(order);
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);

  std::vector<std::array<int64_t, 3>> cell(p.size());
  for (size_t k = 0; k < p.size(); ++k) cell[k] = cellOf(grid, bounds, p.x[order[k]], p.y[order[k]], p.z[order[k]]);

  size_t covered = 0;
  std::vector<uint64_t> keys;  // every cell's key, then one of an empty cell
  for (size_t c = 0; c < grid.cellCount(); ++c) {
    ASSERT_LT(grid.cellBegin(c), grid.cellEnd(c));
    const auto& own = cell[grid.cellBegin(c)];
    for (uint32_t k = grid.cellBegin(c) + 1; k < grid.cellEnd(c); ++k) {
      EXPECT_EQ(cell[k], own);
      EXPECT_LT(order[k - 1], order[k]) << "slots of one cell keep their previous order";
    }
    if (c > 0) {
      EXPECT_NE(cell[grid.cellBegin(c - 1)], own) << "each cell appears once";
    }
    std::set<uint32_t> block;
    for (const NeighborGrid::Row& row : grid.neighborRows(c))
      for (uint32_t k = grid.cellBegin(row.first); k < grid.cellBegin(row.last); ++k)
        EXPECT_TRUE(block.insert(k).second) << "a slot appears in two rows";
    std::set<uint32_t> expected;
    for (uint32_t k = 0; k < p.size(); ++k) {
      bool near = true;
      for (int a = 0; a < 3; ++a) near = near && std::abs(cell[k][a] - own[a]) <= 1;
      if (near) expected.insert(k);
    }
    EXPECT_EQ(block, expected) << "cell " << c;
    covered += grid.cellEnd(c) - grid.cellBegin(c);
    const uint32_t first = order[grid.cellBegin(c)];
    keys.push_back(grid.keyOf(p.x[first], p.y[first], p.z[first]));
  }
  EXPECT_EQ(covered, p.size());
  keys.push_back(grid.keyOf(5.f, 5.f, 5.f));
  ASSERT_TRUE(std::is_sorted(keys.begin(), keys.end())) << "cells are in key order";
  std::vector<uint32_t> counts;
  grid.countsAt(keys, counts);
  ASSERT_EQ(counts.size(), keys.size());
  for (size_t c = 0; c < grid.cellCount(); ++c) EXPECT_EQ(counts[c], grid.cellEnd(c) - grid.cellBegin(c));
  EXPECT_EQ(counts.back(), 0u);
}

TEST(NeighborGrid, OrderIsTheSameOnAnyThreadCountAndAfterRebuilding) {
  const Box3 bounds{Vec3f(-1, -1, -1), Vec3f(1, 1, 1)};
  const Points p = scatteredPoints(20000, 8);
  auto build = [&](int threads) {
    omp_set_num_threads(threads);
    NeighborGrid grid;
    grid.configure(bounds, 0.07f);
    std::vector<uint32_t> order;
    grid.build(p.x.data(), p.y.data(), p.z.data(), p.size(), order);
    return order;
  };
  const std::vector<uint32_t> one = build(1), two = build(2);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one, two);

  // Rebuilding from the sorted slots gives the identity: the order is a function of the cells.
  Points q;
  for (uint32_t k : one) q.x.push_back(p.x[k]), q.y.push_back(p.y[k]), q.z.push_back(p.z[k]);
  NeighborGrid grid;
  grid.configure(bounds, 0.07f);
  std::vector<uint32_t> again;
  grid.build(q.x.data(), q.y.data(), q.z.data(), q.size(), again);
  for (size_t k = 0; k < again.size(); ++k) ASSERT_EQ(again[k], k);
}

TEST(NeighborGrid, NoParticlesGiveNoCells) {
  NeighborGrid grid;
  grid.configure(Box3{Vec3f(0, 0, 0), Vec3f(1, 1, 1)}, 0.5f);
  std::vector<uint32_t> order{7};
  grid.build(nullptr, nullptr, nullptr, 0, order);
  EXPECT_TRUE(order.empty());
  EXPECT_EQ(grid.cellCount(), 0u);
  std::vector<uint32_t> counts;
  grid.countsAt({grid.keyOf(0.5f, 0.5f, 0.5f)}, counts);
  EXPECT_EQ(counts, std::vector<uint32_t>{0});
}

}  // namespace
}  // namespace kinvis
