#include "kinvis/core/large_memory.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <new>

namespace kinvis {

namespace {
constexpr size_t kHugePage = size_t(2) << 20;
constexpr size_t kChunk = size_t(64) << 20;
constexpr size_t kAlign = 64;
}  // namespace

void adviseHugePages(void* p, size_t bytes) {
#ifdef MADV_HUGEPAGE
  const auto begin = reinterpret_cast<uintptr_t>(p);
  const uintptr_t lo = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t hi = (begin + bytes) & ~(kHugePage - 1);
  if (p && hi > lo && hi - lo >= kHugePage) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}

void touchPages(void* p, size_t bytes) {
  constexpr size_t kPage = 4096;
  auto* c = static_cast<volatile char*>(p);
  const std::ptrdiff_t pages = std::ptrdiff_t((bytes + kPage - 1) / kPage);
#pragma omp parallel for schedule(static) if (pages >= 1024)
  for (std::ptrdiff_t i = 0; i < pages; ++i) c[size_t(i) * kPage] = 0;
}

LargeArena::~LargeArena() {
  for (const Chunk& c : chunks_) munmap(c.base, c.size);
}

void* LargeArena::allocate(size_t bytes) {
  bytes = (bytes + kAlign - 1) & ~(kAlign - 1);
  const std::lock_guard lock(mutex_);
  if (chunks_.empty() || used_ + bytes > chunks_.back().size) {
    // Fresh anonymous pages are zero; the chunk is a multiple of the huge page so that most of it
    // can be backed by them.
    const size_t size = std::max(kChunk, (bytes + kHugePage - 1) & ~(kHugePage - 1));
    void* base = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (base == MAP_FAILED) throw std::bad_alloc();
    adviseHugePages(base, size);
    chunks_.push_back({static_cast<char*>(base), size});
    used_ = 0;
  }
  void* p = chunks_.back().base + used_;
  used_ += bytes;
  return p;
}

size_t LargeArena::reservedBytes() const {
  const std::lock_guard lock(mutex_);
  size_t n = 0;
  for (const Chunk& c : chunks_) n += c.size;
  return n;
}

}  // namespace kinvis
