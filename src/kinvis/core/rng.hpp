#pragma once
// Counter-based random numbers: a value is a pure function of (seed, stream, counter), so results
// do not depend on how work is split between threads (DESIGN.md: deterministic on any thread
// count). Each particle draws from its own stream keyed by its id and the step number.
#include <cstdint>

namespace kinvis {

/// SplitMix64 finaliser: a strong 64-bit mix, the basis of every draw.
inline constexpr uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// A small deterministic generator for one (seed, stream) pair; cheap to construct per particle.
class Rng {
 public:
  /// seed: the user's --seed; stream: e.g. particle id; salt: e.g. step number or purpose.
  constexpr Rng(uint64_t seed, uint64_t stream = 0, uint64_t salt = 0)
      : state_(mix64(seed ^ mix64(stream ^ mix64(salt + 0x632be59bd9b4e019ull)))) {}

  /// Next 64 random bits.
  constexpr uint64_t next() { return mix64(state_ += 0x9e3779b97f4a7c15ull); }
  /// Uniform in [0, 1).
  float uniform() { return float(next() >> 40) * (1.0f / 16777216.0f); }
  /// Uniform in [0, 1) with double precision.
  double uniformDouble() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform integer in [0, n); n > 0.
  uint64_t below(uint64_t n) { return uint64_t((__uint128_t(next()) * n) >> 64); }
  /// Standard normal (Box-Muller).
  double normal();

 private:
  uint64_t state_;
};

}  // namespace kinvis
