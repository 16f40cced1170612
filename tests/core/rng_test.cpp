// The counter-based RNG: a pure function of (seed, stream, salt), so equal keys give equal
// sequences on any thread; distinct keys give independent, uniformly distributed numbers.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <vector>

#include "kinvis/core/rng.hpp"

namespace kinvis {
namespace {

TEST(Rng, Mix64IsSplitMix64) {
  // The first outputs of SplitMix64 from state 0 (Vigna's reference implementation).
  static_assert(mix64(0) == 0xe220a8397b1dcdafull);
  EXPECT_EQ(mix64(0x9e3779b97f4a7c15ull), 0x6e789e6aa1b965f4ull);
}

TEST(Rng, SameKeyGivesTheSameSequence) {
  Rng a(42, 7, 3), b(42, 7, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next()) << i;
  // Known values, so a change of the generator (and of every seeded result) does not go unseen.
  Rng c(1, 2, 3);
  EXPECT_EQ(c.next(), 0x328370f831e952c6ull);
  EXPECT_EQ(c.next(), 0x6c45f4427e85d560ull);
}

TEST(Rng, SeedStreamAndSaltEachChangeTheSequence) {
  std::set<uint64_t> firsts;
  for (uint64_t seed = 0; seed < 20; ++seed)
    for (uint64_t stream = 0; stream < 20; ++stream)
      for (uint64_t salt = 0; salt < 20; ++salt) firsts.insert(Rng(seed, stream, salt).next());
  EXPECT_EQ(firsts.size(), 8000u);  // no two keys of 8,000 collide
  // Swapping the roles of stream and salt gives other numbers too.
  EXPECT_NE(Rng(1, 2, 3).next(), Rng(1, 3, 2).next());
}

TEST(Rng, UniformIsInRangeAndFlat) {
  Rng rng(5);
  constexpr int kBins = 64, kDraws = 640000;
  std::array<int, kBins> bins{};
  double sum = 0;
  for (int i = 0; i < kDraws; ++i) {
    const float u = rng.uniform();
    ASSERT_GE(u, 0.f);
    ASSERT_LT(u, 1.f);
    sum += u;
    ++bins[int(u * kBins)];
  }
  EXPECT_NEAR(sum / kDraws, 0.5, 0.002);
  // Chi-square with 63 degrees of freedom: mean 63, sd ~11; 120 is beyond p = 1e-5.
  const double expected = double(kDraws) / kBins;
  double chi2 = 0;
  for (int n : bins) chi2 += (n - expected) * (n - expected) / expected;
  EXPECT_LT(chi2, 120.0);
  EXPECT_GT(chi2, 25.0);  // and not suspiciously even
}

TEST(Rng, UniformDoubleAndBelowAreInRange) {
  Rng rng(9);
  std::array<int, 7> counts{};
  for (int i = 0; i < 70000; ++i) {
    const double u = rng.uniformDouble();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const uint64_t k = rng.below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int n : counts) EXPECT_NEAR(n, 10000, 500);
  EXPECT_EQ(rng.below(1), 0u);
}

TEST(Rng, NormalHasMeanZeroAndUnitVariance) {
  Rng rng(11);
  constexpr int kDraws = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  int within1 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rng.normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x, sum2 += x * x, sum4 += x * x * x * x;
    within1 += std::abs(x) < 1;
  }
  EXPECT_NEAR(sum / kDraws, 0.0, 0.01);
  EXPECT_NEAR(sum2 / kDraws, 1.0, 0.02);
  EXPECT_NEAR(sum4 / kDraws, 3.0, 0.1);                  // a normal's kurtosis
  EXPECT_NEAR(double(within1) / kDraws, 0.6827, 0.005);  // one sigma
}

TEST(Rng, NeighbouringStreamsAreUncorrelated) {
  // Particle i and i+1 draw from streams i and i+1: their first numbers must not move together.
  constexpr int kN = 100000;
  double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = Rng(3, i, 17).uniformDouble(), y = Rng(3, i + 1, 17).uniformDouble();
    sx += x, sy += y, sxy += x * y, sxx += x * x, syy += y * y;
  }
  const double cov = sxy / kN - sx / kN * sy / kN;
  const double r = cov / std::sqrt((sxx / kN - sx / kN * sx / kN) * (syy / kN - sy / kN * sy / kN));
  EXPECT_LT(std::abs(r), 0.015);  // ~4.7 standard errors of 1/sqrt(N)
}

}  // namespace
}  // namespace kinvis
