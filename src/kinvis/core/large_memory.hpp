#pragma once
// Large buffers backed by transparent huge pages. A scan's samples, its fields' bricks and the
// textures' staging run to gigabytes; touched 4 KiB page by 4 KiB page, their first writes cost
// a page fault each, and on a virtual machine a fault costs microseconds (a 512^3 scan took a
// million of them, a third of its time to first frame). Backed by 2 MiB pages they take 512x fewer.
// Where the system gives no huge pages (THP off), these are ordinary pages: nothing else changes.
#include <cstddef>
#include <memory>
#include <mutex>
#include <type_traits>
#include <vector>

namespace kinvis {

/// Asks the kernel to back the 2 MiB-aligned part of [p, p + bytes) with huge pages. Call it
/// before the memory is first written: pages already touched stay as they are. Without effect
/// below 4 MiB or where the kernel says no.
void adviseHugePages(void* p, size_t bytes);

/// Writes one byte of every page of [p, p + bytes) from all threads, so that the kernel clears the
/// fresh pages in parallel rather than on the one thread that first fills them.
void touchPages(void* p, size_t bytes);

/// `v` resized to `n` elements (of a trivial type), its new buffer advised for huge pages and its
/// pages touched in parallel before the elements are written.
template <class T>
void resizeLarge(std::vector<T>& v, size_t n) {
  static_assert(std::is_trivial_v<T>);
  if (n > v.capacity()) {
    std::vector<T> fresh;
    fresh.reserve(n);
    adviseHugePages(fresh.data(), n * sizeof(T));
    touchPages(fresh.data(), n * sizeof(T));  // storage the vector holds, not yet its elements
    fresh.insert(fresh.end(), v.begin(), v.end());
    v.swap(fresh);
  }
  v.resize(n);
}

/// Memory handed out in pieces from chunks of 64 MiB or more, never returned one by one: all of it
/// goes when the arena does. The pieces are zero (fresh pages), aligned to 64 bytes; `allocate` is
/// thread-safe.
class LargeArena {
 public:
  LargeArena() = default;
  LargeArena(const LargeArena&) = delete;
  LargeArena& operator=(const LargeArena&) = delete;
  ~LargeArena();

  /// `bytes` of zeroed memory, valid as long as the arena.
  void* allocate(size_t bytes);
  /// Bytes of the chunks taken from the system.
  size_t reservedBytes() const;

 private:
  struct Chunk {
    char* base;
    size_t size;
  };
  mutable std::mutex mutex_;
  std::vector<Chunk> chunks_;
  size_t used_ = 0;  // bytes handed out of the last chunk
};

}  // namespace kinvis
