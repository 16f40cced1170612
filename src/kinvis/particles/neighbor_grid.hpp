#pragma once
// Uniform grid over particle positions, rebuilt every step (Sec. IV-G): a hash of the occupied
// cells only, so memory follows the particle count rather than the box volume. Particles are
// reordered by cell so that each cell's 27-cell neighbourhood is a few contiguous spans.
#include <array>
#include <cstdint>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// Occupied grid cells and the particles in them.
class NeighborGrid {
 public:
  /// Sets the cell edge (world units) and the grid origin; cells are keyed relative to it.
  void configure(const Box3& bounds, float cellSize);
  /// Bins n positions; fills `order` (new slot k = old slot order[k]) so that slots of one cell
  /// are contiguous, cells in order of first appearance (stable, deterministic).
  void build(const float* x, const float* y, const float* z, size_t n, std::vector<uint32_t>& order);

  /// Number of occupied cells.
  size_t cellCount() const { return cellStart_.size() - 1; }
  /// Slots of cell c (after applying the order): [cellBegin(c), cellEnd(c)).
  uint32_t cellBegin(size_t c) const { return cellStart_[c]; }
  uint32_t cellEnd(size_t c) const { return cellStart_[c + 1]; }
  /// The up to 27 occupied cells around c (including c), -1 where a cell is empty.
  const std::array<int32_t, 27>& neighborCells(size_t c) const { return neighbors_[c]; }
  /// Cell edge length, world units.
  float cellSize() const { return cellSize_; }
  /// Key of the cell containing point p (for lookups of other grids on the same geometry).
  uint64_t keyOf(float x, float y, float z) const;
  /// Occupied cell with this key, or -1.
  int32_t find(uint64_t key) const;
  /// Particle count of the cell with this key (0 when empty).
  uint32_t countAt(uint64_t key) const {
    const int32_t c = find(key);
    return c < 0 ? 0 : cellEnd(c) - cellBegin(c);
  }

 private:
  int32_t insert(uint64_t key);

  Vec3f origin_{0, 0, 0};
  float cellSize_ = 1, invCell_ = 1;
  std::vector<uint64_t> tableKey_;
  std::vector<int32_t> tableCell_;
  uint64_t mask_ = 0;
  std::vector<uint64_t> cellKey_;
  std::vector<uint32_t> cellStart_{0};
  std::vector<std::array<int32_t, 27>> neighbors_;
  std::vector<uint64_t> particleKey_;
  std::vector<int32_t> particleCell_;
};

}  // namespace kinvis
