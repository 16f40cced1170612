// Large buffers: arena pieces are zeroed, aligned, disjoint and live as long as the arena;
// resizeLarge keeps what a vector held.
#include "kinvis/core/large_memory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <thread>
#include <utility>
#include <vector>

namespace kinvis {
namespace {

TEST(LargeArena, PiecesAreZeroAlignedAndDisjoint) {
  LargeArena arena;
  std::vector<std::pair<char*, size_t>> pieces;
  // Sizes like a brick's (17^3 samples of 4 or 10 floats), odd ones, and one over a chunk.
  for (size_t bytes : {size_t(196520), size_t(78608), size_t(1), size_t(63), size_t(100) << 20, size_t(196520)}) {
    auto* p = static_cast<char*>(arena.allocate(bytes));
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % 64, 0u) << bytes;
    EXPECT_TRUE(std::all_of(p, p + bytes, [](char c) { return c == 0; })) << bytes;
    std::memset(p, 0x5a, bytes);  // writable, and a later piece must not see it
    pieces.push_back({p, bytes});
  }
  std::sort(pieces.begin(), pieces.end());
  for (size_t i = 1; i < pieces.size(); ++i)
    EXPECT_LE(pieces[i - 1].first + pieces[i - 1].second, pieces[i].first) << "pieces overlap";
  for (const auto& [p, bytes] : pieces)
    EXPECT_TRUE(std::all_of(p, p + bytes, [](char c) { return c == 0x5a; }));
  // Two chunks of 64 MiB for the small pieces at most, and one that holds the 100 MiB piece.
  EXPECT_GE(arena.reservedBytes(), size_t(100) << 20);
  EXPECT_LE(arena.reservedBytes(), size_t(230) << 20);
}

TEST(LargeArena, ThreadsGetDisjointPieces) {
  LargeArena arena;
  constexpr int kThreads = 4, kEach = 2000;
  std::vector<std::vector<uint32_t*>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        auto* p = static_cast<uint32_t*>(arena.allocate(4096));
        std::fill(p, p + 1024, uint32_t(t * kEach + i));
        got[t].push_back(p);
      }
    });
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t)
    for (int i = 0; i < kEach; ++i) {
      const uint32_t* p = got[t][i];
      EXPECT_TRUE(std::all_of(p, p + 1024, [&](uint32_t v) { return v == uint32_t(t * kEach + i); }))
          << "a piece was handed out twice";
    }
}

TEST(LargeMemory, ResizeLargeKeepsTheElements) {
  std::vector<float> v(1000);
  std::iota(v.begin(), v.end(), 0.f);
  resizeLarge(v, size_t(8) << 20);  // 32 MiB: a buffer that is advised
  ASSERT_EQ(v.size(), size_t(8) << 20);
  for (size_t i = 0; i < 1000; ++i) ASSERT_EQ(v[i], float(i));
  EXPECT_TRUE(std::all_of(v.begin() + 1000, v.end(), [](float x) { return x == 0.f; }));
  resizeLarge(v, 10);
  EXPECT_EQ(v.size(), 10u);
  EXPECT_EQ(v[9], 9.f);
  adviseHugePages(nullptr, 0);  // nothing to advise is no error
}

}  // namespace
}  // namespace kinvis
