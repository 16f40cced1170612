#include "kinvis/look/id_index.hpp"

namespace kinvis {

namespace {
inline uint32_t hashId(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  return x ^ (x >> 16);
}
}  // namespace

void IdIndex::build(const uint32_t* ids, size_t n) {
  size_t capacity = 16;
  while (capacity < 2 * n) capacity *= 2;
  keys_.assign(capacity, kEmpty);
  slots_.resize(capacity);
  mask_ = uint32_t(capacity - 1);
  count_ = n;
  for (size_t k = 0; k < n; ++k) {
    uint32_t h = hashId(ids[k]) & mask_;
    while (keys_[h] != kEmpty && keys_[h] != ids[k]) h = (h + 1) & mask_;
    keys_[h] = ids[k];
    slots_[h] = uint32_t(k);
  }
}

int64_t IdIndex::find(uint32_t id) const {
  if (count_ == 0 || id == kEmpty) return -1;
  uint32_t h = hashId(id) & mask_;
  while (keys_[h] != kEmpty) {
    if (keys_[h] == id) return slots_[h];
    h = (h + 1) & mask_;
  }
  return -1;
}

}  // namespace kinvis
