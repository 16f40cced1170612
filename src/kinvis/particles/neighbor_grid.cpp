#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/neighbor_grid.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/core/rng.hpp"

namespace kinvis {

namespace {
constexpr uint64_t kEmpty = ~0ull;
constexpr int kBias = 1 << 20;  // 21 bits per axis, cells in [-2^20, 2^20)

uint64_t packKey(int64_t ix, int64_t iy, int64_t iz) {
  auto clampAxis = [](int64_t v) { return uint64_t(std::clamp<int64_t>(v + kBias, 0, 2 * kBias - 1)); };
  return clampAxis(ix) | (clampAxis(iy) << 21) | (clampAxis(iz) << 42);
}
}  // namespace

void NeighborGrid::configure(const Box3& bounds, float cellSize) {
  cellSize_ = cellSize;
  invCell_ = 1.0f / cellSize;
  origin_ = bounds.empty() ? Vec3f::Zero() : Vec3f(bounds.lo - Vec3f::Constant(cellSize));
}

uint64_t NeighborGrid::keyOf(float x, float y, float z) const {
  return packKey(int64_t(std::floor((x - origin_.x()) * invCell_)),
                 int64_t(std::floor((y - origin_.y()) * invCell_)),
                 int64_t(std::floor((z - origin_.z()) * invCell_)));
}

int32_t NeighborGrid::find(uint64_t key) const {
  if (tableKey_.empty()) return -1;
  for (uint64_t h = mix64(key) & mask_;; h = (h + 1) & mask_) {
    if (tableKey_[h] == key) return tableCell_[h];
    if (tableKey_[h] == kEmpty) return -1;
  }
}

int32_t NeighborGrid::insert(uint64_t key) {
  for (uint64_t h = mix64(key) & mask_;; h = (h + 1) & mask_) {
    if (tableKey_[h] == key) return tableCell_[h];
    if (tableKey_[h] == kEmpty) {
      tableKey_[h] = key;
      tableCell_[h] = int32_t(cellKey_.size());
      cellKey_.push_back(key);
      return tableCell_[h];
    }
  }
}

void NeighborGrid::build(const float* x, const float* y, const float* z, size_t n,
                         std::vector<uint32_t>& order) {
  particleKey_.resize(n);
  particleCell_.resize(n);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t i = 0; i < n; ++i) particleKey_[i] = keyOf(x[i], y[i], z[i]);

  // Particles arrive mostly sorted by cell (the previous step's order), so the number of runs of
  // equal keys bounds the cell count tightly: the table stays small (cache-resident) and is at
  // most half full.
  size_t runs = n > 0 ? 1 : 0;
  for (size_t i = 1; i < n; ++i) runs += particleKey_[i] != particleKey_[i - 1];
  size_t capacity = 64;
  while (capacity < 2 * runs) capacity *= 2;
  mask_ = capacity - 1;
  tableKey_.assign(capacity, kEmpty);
  tableCell_.resize(capacity);
  cellKey_.clear();
  // Sequential insertion keeps cell numbering independent of the thread count; a run of equal
  // keys needs one lookup.
  for (size_t i = 0; i < n; ++i)
    particleCell_[i] = (i > 0 && particleKey_[i] == particleKey_[i - 1]) ? particleCell_[i - 1]
                                                                          : insert(particleKey_[i]);

  const size_t cells = cellKey_.size();
  cellStart_.assign(cells + 1, 0);
  for (size_t i = 0; i < n; ++i) ++cellStart_[particleCell_[i] + 1];
  for (size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  order.resize(n);
  {
    std::vector<uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (size_t i = 0; i < n; ++i) order[fill[particleCell_[i]]++] = uint32_t(i);
  }

  neighbors_.resize(cells);
  constexpr uint64_t kAxis = (1ull << 21) - 1;
#pragma omp parallel for schedule(static) if (cells >= kParallelMin)
  for (size_t c = 0; c < cells; ++c) {
    const uint64_t key = cellKey_[c];
    const int64_t ix = int64_t(key & kAxis), iy = int64_t((key >> 21) & kAxis),
                  iz = int64_t((key >> 42) & kAxis);
    int k = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          neighbors_[c][k++] = find(packKey(ix + dx - kBias, iy + dy - kBias, iz + dz - kBias));
  }
}

}  // namespace kinvis
