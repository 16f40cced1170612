#include "kinvis/volume/iso_choice.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

uint64_t ValueHistogram::total() const {
  uint64_t n = 0;
  for (uint64_t c : counts) n += c;
  return n;
}

ValueHistogram valueHistogram(const ScalarVolume& volume, int bins) {
  KINVIS_CHECK(bins >= 2, "a histogram needs at least two bins");
  ValueHistogram h;
  const auto [lo, hi] = volume.valueRange();
  h.lo = lo, h.hi = hi;
  h.counts.assign(size_t(bins), 0);
  const double scale = hi > lo ? double(bins) / (double(hi) - double(lo)) : 0.0;
  for (float v : volume.values) {
    const int b = int((double(v) - double(lo)) * scale);
    ++h.counts[size_t(std::clamp(b, 0, bins - 1))];
  }
  return h;
}

double otsuThreshold(const ValueHistogram& h) {
  const size_t n = h.counts.size();
  if (n < 2 || !(h.hi > h.lo)) return 0.5 * (h.lo + h.hi);
  // Class 0 = bins [0, k], class 1 = bins (k, n); the threshold is the edge binLow(k + 1).
  double total = 0, sum = 0;
  for (size_t b = 0; b < n; ++b) total += double(h.counts[b]), sum += double(h.counts[b]) * (double(b) + 0.5);
  double w0 = 0, sum0 = 0, best = -1;
  std::vector<double> between(n - 1, 0.0);
  for (size_t k = 0; k + 1 < n; ++k) {
    w0 += double(h.counts[k]);
    sum0 += double(h.counts[k]) * (double(k) + 0.5);
    const double w1 = total - w0;
    if (w0 > 0 && w1 > 0) {
      const double d = sum0 / w0 - (sum - sum0) / w1;
      between[k] = (w0 / total) * (w1 / total) * d * d;
    }
    best = std::max(best, between[k]);
  }
  // The first run of edges within rounding of the best: its middle.
  const double tol = 1e-9 * best;
  size_t first = 0;
  while (first + 1 < n - 1 && between[first] < best - tol) ++first;
  size_t last = first;
  while (last + 1 < n - 1 && between[last + 1] >= best - tol) ++last;
  return 0.5 * (h.binLow(first + 1) + h.binLow(last + 1));
}

IsoChoice chooseIso(const ScalarVolume& volume) {
  IsoChoice c;
  if (std::isfinite(volume.suggestedIso)) {
    c.value = volume.suggestedIso;
    c.reason = "suggested by " + (volume.source.empty() ? std::string("the builtin") : volume.source);
    return c;
  }
  c.fromData = true;
  const ValueHistogram h = valueHistogram(volume);
  if (!(h.hi > h.lo)) {
    c.value = h.lo;
    c.reason = "the volume is constant";
    return c;
  }
  c.value = otsuThreshold(h);
  c.reason = "chosen from the histogram (Otsu)";
  return c;
}

}  // namespace kinvis
