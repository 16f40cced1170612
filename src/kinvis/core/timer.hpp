#pragma once
// Wall-clock stopwatch for metrics (never for tests: see docs/PERFORMANCE.md).
#include <chrono>

namespace kinvis {

/// Measures elapsed wall time in seconds since construction or the last reset().
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  /// Restarts the measurement.
  void reset() { start_ = std::chrono::steady_clock::now(); }
  /// Seconds since start.
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace kinvis
