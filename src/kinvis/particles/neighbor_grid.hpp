#pragma once
// Uniform grid over particle positions, rebuilt every step (Sec. IV-G). Only occupied cells are
// stored, sorted by key (z, then y, then x), so memory follows the particle count rather than the
// box volume. Particles are reordered by cell; the three cells of one x-row of a 27-cell block are
// then consecutive, and the block is at most 9 contiguous spans of particles.
#include <array>
#include <cstdint>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// Occupied grid cells and the particles in them.
class NeighborGrid {
 public:
  /// Consecutive occupied cells [first, last) of one row of a block (first == last: none).
  struct Row {
    uint32_t first = 0, last = 0;
  };

  /// Sets the cell edge (world units) and the grid origin; cells are keyed relative to it.
  void configure(const Box3& bounds, float cellSize);
  /// Bins n positions; fills `order` (new slot k = old slot order[k]) so that slots of one cell
  /// are contiguous and keep their previous relative order, cells in key order (deterministic:
  /// independent of the thread count).
  void build(const float* x, const float* y, const float* z, size_t n, std::vector<uint32_t>& order);

  /// Number of occupied cells.
  size_t cellCount() const { return cellStart_.size() - 1; }
  /// Slots of cell c (after applying the order): [cellBegin(c), cellEnd(c)).
  uint32_t cellBegin(size_t c) const { return cellStart_[c]; }
  uint32_t cellEnd(size_t c) const { return cellStart_[c + 1]; }
  /// The occupied cells of the 3x3x3 block around c, as its 9 x-rows (c's own row included).
  /// The slots of a row are one span: [cellBegin(first), cellBegin(last)).
  const std::array<Row, 9>& neighborRows(size_t c) const { return rows_[c]; }
  /// The occupied cells of the 3x3x3 block around any point (its cell may be empty), as 9 x-rows
  /// like neighborRows: the slots of a row are [cellBegin(first), cellBegin(last)).
  std::array<Row, 9> rowsAround(float x, float y, float z) const;
  /// Cell edge length, world units.
  float cellSize() const { return cellSize_; }
  /// Key of the cell containing point p (for lookups of other grids on the same geometry).
  uint64_t keyOf(float x, float y, float z) const;
  /// Particle counts of the cells with these keys (ascending; 0 for an empty cell): one merge
  /// with the sorted cells.
  void countsAt(const std::vector<uint64_t>& sortedKeys, std::vector<uint32_t>& counts) const;

 private:
  void findRows();

  Vec3f origin_{0, 0, 0};
  float cellSize_ = 1, invCell_ = 1;
  std::vector<uint64_t> cellKey_;  // sorted
  std::vector<uint32_t> cellStart_{0};
  std::vector<std::array<Row, 9>> rows_;
  std::vector<uint64_t> particleKey_;
  std::vector<uint64_t> compact_, sortedKey_;  // each particle's cell index in the box of occupied cells
  std::vector<uint32_t> scratch_;
};

}  // namespace kinvis
