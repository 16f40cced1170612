#pragma once
// The isovalue kinvis uses when the user gives neither --iso nor --ptf (issue 14): a builtin's
// suggested isovalue, else Otsu's threshold of the value histogram (docs/volumes.md, "Isovalue
// chosen from the data").
#include <cstdint>
#include <string>
#include <vector>

namespace kinvis {

struct ScalarVolume;

/// Counts of a volume's values in equal bins over [lo, hi] (the value range; hi in the last bin).
struct ValueHistogram {
  double lo = 0, hi = 0;          ///< value range, scalar units
  std::vector<uint64_t> counts;   ///< samples per bin, bins of width (hi - lo) / counts.size()

  /// Width of one bin, scalar units (0 for a constant volume).
  double binWidth() const { return counts.empty() ? 0.0 : (hi - lo) / double(counts.size()); }
  /// Lower edge of bin b, scalar units.
  double binLow(size_t b) const { return lo + double(b) * binWidth(); }
  /// Total number of samples.
  uint64_t total() const;
};

/// Histogram of volume.values in `bins` (>= 2) equal bins over the value range.
ValueHistogram valueHistogram(const ScalarVolume& volume, int bins = 256);

/// Otsu's threshold of a histogram: the bin edge that maximises the between-class variance
/// w0 w1 (mu0 - mu1)^2; where several edges tie (e.g. an empty stretch between two classes) the
/// middle of the tied run, so a binary label map gives the middle of its two values.
double otsuThreshold(const ValueHistogram& histogram);

/// An isovalue and why it was chosen.
struct IsoChoice {
  double value = 0;        ///< the isovalue, scalar units
  bool fromData = false;   ///< true when computed from the values (not the builtin's suggestion)
  std::string reason;      ///< short, e.g. "chosen from the histogram (Otsu)"
};

/// The default isovalue of a volume: its suggestedIso when finite, else Otsu's threshold of a
/// 256-bin value histogram (the range's middle for a constant volume).
IsoChoice chooseIso(const ScalarVolume& volume);

}  // namespace kinvis
