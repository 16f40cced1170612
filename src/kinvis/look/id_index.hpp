#pragma once
// Finds a particle's slot of the previous frame from its stable id. The Simulation reorders slots
// every step, so per-particle history (colour averaging, stroke tails) is keyed by id.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace kinvis {

/// Open-addressing hash table from particle id to slot index, rebuilt each frame in O(n).
class IdIndex {
 public:
  /// Indexes ids[0..n): afterwards find(ids[k]) == k. Ids must be unique.
  void build(const uint32_t* ids, size_t n);
  /// Slot of `id` in the indexed frame, or -1 when it was not there.
  int64_t find(uint32_t id) const;
  /// Number of indexed ids.
  size_t size() const { return count_; }

 private:
  static constexpr uint32_t kEmpty = 0xffffffffu;
  std::vector<uint32_t> keys_, slots_;
  uint32_t mask_ = 0;
  size_t count_ = 0;
};

}  // namespace kinvis
