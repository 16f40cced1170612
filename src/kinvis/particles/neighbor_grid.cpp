#include "kinvis/particles/neighbor_grid.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/core/parallel.hpp"

namespace kinvis {

namespace {
constexpr int kBits = 21;  // bits per axis: cells in [-2^20, 2^20) around the origin
constexpr int64_t kBias = int64_t(1) << (kBits - 1);
constexpr int64_t kAxisMax = (int64_t(1) << kBits) - 1;

uint64_t packBiased(int64_t ix, int64_t iy, int64_t iz) {
  return uint64_t(ix) | (uint64_t(iy) << kBits) | (uint64_t(iz) << (2 * kBits));
}
int64_t axisOf(uint64_t key, int a) { return int64_t((key >> (a * kBits)) & uint64_t(kAxisMax)); }
}  // namespace

void NeighborGrid::configure(const Box3& bounds, float cellSize) {
  cellSize_ = cellSize;
  invCell_ = 1.0f / cellSize;
  origin_ = bounds.empty() ? Vec3f::Zero() : Vec3f(bounds.lo - Vec3f::Constant(cellSize));
}

uint64_t NeighborGrid::keyOf(float x, float y, float z) const {
  auto axis = [&](float v, float o) {
    return std::clamp<int64_t>(int64_t(std::floor((v - o) * invCell_)) + kBias, 0, kAxisMax);
  };
  return packBiased(axis(x, origin_.x()), axis(y, origin_.y()), axis(z, origin_.z()));
}

void NeighborGrid::countsAt(const std::vector<uint64_t>& sortedKeys, std::vector<uint32_t>& counts) const {
  counts.resize(sortedKeys.size());
  size_t c = 0;
  for (size_t k = 0; k < sortedKeys.size(); ++k) {
    while (c < cellKey_.size() && cellKey_[c] < sortedKeys[k]) ++c;
    counts[k] = c < cellKey_.size() && cellKey_[c] == sortedKeys[k] ? cellEnd(c) - cellBegin(c) : 0;
  }
}

std::array<NeighborGrid::Row, 9> NeighborGrid::rowsAround(float x, float y, float z) const {
  std::array<Row, 9> rows{};
  const uint64_t key = keyOf(x, y, z);
  // An occupied cell has its rows already; only an empty one needs the 18 searches.
  const auto cell = std::lower_bound(cellKey_.begin(), cellKey_.end(), key);
  if (cell != cellKey_.end() && *cell == key) return rows_[size_t(cell - cellKey_.begin())];
  const int64_t ix = axisOf(key, 0), iy = axisOf(key, 1), iz = axisOf(key, 2);
  int r = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy, ++r) {
      const int64_t ry = iy + dy, rz = iz + dz;
      if (ry < 0 || ry > kAxisMax || rz < 0 || rz > kAxisMax) continue;
      const uint64_t lo = packBiased(std::max<int64_t>(ix - 1, 0), ry, rz);
      const uint64_t hi = packBiased(std::min(ix + 1, kAxisMax), ry, rz);
      const auto first = std::lower_bound(cellKey_.begin(), cellKey_.end(), lo);
      const auto last = std::upper_bound(first, cellKey_.end(), hi);
      rows[r] = {uint32_t(first - cellKey_.begin()), uint32_t(last - cellKey_.begin())};
    }
  return rows;
}

void NeighborGrid::build(const float* x, const float* y, const float* z, size_t n,
                         std::vector<uint32_t>& order) {
  cellKey_.clear();
  rows_.clear();
  if (n == 0) {
    order.clear();
    cellStart_.assign(1, 0);
    return;
  }
  particleKey_.resize(n);
  int64_t lo[3] = {kAxisMax, kAxisMax, kAxisMax}, hi[3] = {0, 0, 0};
#pragma omp parallel for schedule(static) if (n >= kParallelMin) reduction(min : lo[:3]) reduction(max : hi[:3])
  for (size_t i = 0; i < n; ++i) {
    const uint64_t key = keyOf(x[i], y[i], z[i]);
    particleKey_[i] = key;
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], axisOf(key, a)), hi[a] = std::max(hi[a], axisOf(key, a));
  }

  // Sort the slots by cell with a stable LSD radix sort on the cell's index in the box of occupied
  // cells (z, then y, then x: the order of the keys), so slots of a cell keep their order.
  const uint64_t nx = uint64_t(hi[0] - lo[0] + 1), ny = uint64_t(hi[1] - lo[1] + 1);
  const uint64_t nz = uint64_t(hi[2] - lo[2] + 1);
  compact_.resize(n);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t i = 0; i < n; ++i) {
    const uint64_t key = particleKey_[i];
    compact_[i] = (uint64_t(axisOf(key, 2) - lo[2]) * ny + uint64_t(axisOf(key, 1) - lo[1])) * nx +
                  uint64_t(axisOf(key, 0) - lo[0]);
  }
  int bits = 1;
  while (bits < 64 && (uint64_t(1) << bits) < nx * ny * nz) ++bits;
  constexpr int kDigit = 11;
  constexpr size_t kBuckets = size_t(1) << kDigit;
  const int passes = (bits + kDigit - 1) / kDigit;
  // Every pass's histogram from one read of the keys; then each pass moves (key, slot) pairs,
  // reading them in order.
  std::vector<uint32_t> count(size_t(passes) * kBuckets, 0u);
  for (size_t i = 0; i < n; ++i)
    for (int pass = 0; pass < passes; ++pass) ++count[pass * kBuckets + ((compact_[i] >> (pass * kDigit)) & (kBuckets - 1))];
  order.resize(n);
  for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
  sortedKey_.resize(n);
  scratch_.resize(n);
  for (int pass = 0; pass < passes; ++pass) {
    uint32_t* start = &count[pass * kBuckets];
    uint32_t sum = 0;
    for (size_t d = 0; d < kBuckets; ++d) {
      const uint32_t k = start[d];
      start[d] = sum;
      sum += k;
    }
    const int shift = pass * kDigit;
    for (size_t i = 0; i < n; ++i) {
      const uint32_t to = start[(compact_[i] >> shift) & (kBuckets - 1)]++;
      sortedKey_[to] = compact_[i];
      scratch_[to] = order[i];
    }
    compact_.swap(sortedKey_);
    order.swap(scratch_);
  }

  // compact_ now holds the sorted cell indices: a cell starts where it changes.
  cellStart_.clear();
  for (size_t k = 0; k < n; ++k)
    if (k == 0 || compact_[k] != compact_[k - 1]) {
      cellKey_.push_back(particleKey_[order[k]]);
      cellStart_.push_back(uint32_t(k));
    }
  cellStart_.push_back(uint32_t(n));
  findRows();
}

void NeighborGrid::findRows() {
  // For each of the 9 rows (dy, dz), the cells of the row around cell c start at the first key
  // >= (x-1, y+dy, z+dz). That bound grows with c (keys order z, y, x lexicographically), so one
  // pointer per row moves forward over the sorted keys, mostly by 0 to 2 cells; each chunk of
  // cells starts its pointers with a binary search. A sentinel key ends the array.
  const size_t cells = cellKey_.size();
  cellKey_.push_back(~0ull);
  rows_.resize(cells);
  constexpr size_t kChunk = 2048;
  const size_t chunks = (cells + kChunk - 1) / kChunk;
  const uint64_t* keys = cellKey_.data();
#pragma omp parallel for schedule(static) if (cells >= kParallelMin)
  for (size_t chunk = 0; chunk < chunks; ++chunk) {
    const size_t c0 = chunk * kChunk, c1 = std::min(cells, c0 + kChunk);
    std::array<size_t, 9> at;
    at.fill(~size_t(0));
    for (size_t c = c0; c < c1; ++c) {
      const uint64_t key = keys[c];
      const int64_t ix = axisOf(key, 0), iy = axisOf(key, 1), iz = axisOf(key, 2);
      int r = 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy, ++r) {
          Row& row = rows_[c][r];
          const int64_t ry = iy + dy, rz = iz + dz;
          if (ry < 0 || ry > kAxisMax || rz < 0 || rz > kAxisMax) {
            row = {0, 0};
            continue;
          }
          const uint64_t lo = packBiased(std::max<int64_t>(ix - 1, 0), ry, rz);
          const uint64_t hi = packBiased(std::min(ix + 1, kAxisMax), ry, rz);
          size_t& p = at[r];
          if (p == ~size_t(0)) p = size_t(std::lower_bound(keys, keys + cells, lo) - keys);
          // Branch-free steps for the common small moves; a search for a jump to another row.
          p += keys[p] < lo;
          p += keys[p] < lo;
          if (keys[p] < lo) p = size_t(std::lower_bound(keys + p, keys + cells, lo) - keys);
          size_t q = p;
          q += keys[q] <= hi;
          q += keys[q] <= hi;
          q += keys[q] <= hi;
          row = {uint32_t(p), uint32_t(q)};
        }
    }
  }
  cellKey_.pop_back();
}

}  // namespace kinvis
