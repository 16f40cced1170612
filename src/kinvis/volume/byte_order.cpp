#include "kinvis/volume/byte_order.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/log.hpp"

namespace kinvis {

namespace {

enum class Stored { Int16, Uint16, Int32, Uint32, Float32 };

std::optional<Stored> storedOf(const std::string& name) {
  if (name == "int16") return Stored::Int16;
  if (name == "uint16") return Stored::Uint16;
  if (name == "int32") return Stored::Int32;
  if (name == "uint32") return Stored::Uint32;
  if (name == "float32") return Stored::Float32;
  return std::nullopt;
}

uint16_t swap16(uint16_t x) { return uint16_t((x >> 8) | (x << 8)); }
uint32_t swap32(uint32_t x) {
  return (x >> 24) | ((x >> 8) & 0xff00u) | ((x << 8) & 0xff0000u) | (x << 24);
}

// The sample `v` (read as `type`) with its stored bytes in the other order; NaN where `v` is not
// a value of that type (a reader that rescaled its samples), so that the pair is left out.
double swapped(float v, Stored type) {
  const double d = v;
  const auto inRange = [&](double lo, double hi) { return d >= lo && d <= hi && d == std::nearbyint(d); };
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  switch (type) {
    case Stored::Int16:
      return inRange(-32768, 32767) ? double(int16_t(swap16(uint16_t(int16_t(d))))) : kNaN;
    case Stored::Uint16:
      return inRange(0, 65535) ? double(swap16(uint16_t(d))) : kNaN;
    case Stored::Int32:  // 2^31 - 1 is 2^31 in float: taken as the type's top
      return inRange(-2147483648.0, 2147483648.0)
                 ? double(int32_t(swap32(uint32_t(int64_t(std::min(d, 2147483647.0)))))) : kNaN;
    case Stored::Uint32:
      return inRange(0, 4294967296.0) ? double(swap32(uint32_t(std::min(d, 4294967295.0)))) : kNaN;
    case Stored::Float32:
      return double(std::bit_cast<float>(swap32(std::bit_cast<uint32_t>(v))));
  }
  return kNaN;
}

// Sums for the correlation of pairs (x, y).
struct Correlation {
  double n = 0, x = 0, y = 0, xx = 0, yy = 0, xy = 0;
  void add(double a, double b) { n += 1, x += a, y += b, xx += a * a, yy += b * b, xy += a * b; }
  double value() const {
    const double vx = n * xx - x * x, vy = n * yy - y * y;
    return vx > 0 && vy > 0 ? (n * xy - x * y) / std::sqrt(vx * vy) : 0.0;
  }
};

// Float samples in the wrong byte order span 1e-40 to 1e38: log-compressed (sign kept), their few
// huge values do not decide the correlation. Integers are bounded by their type and compared as
// they are (a log would flatten the noise of dim scans into their signal).
double compressed(double v, Stored type) {
  return type == Stored::Float32 ? std::copysign(std::log1p(std::abs(v)), v) : v;
}

}  // namespace

std::optional<ByteOrderEvidence> byteOrderEvidence(const ScalarVolume& volume) {
  const std::optional<Stored> type = storedOf(volume.storedType);
  const size_t nx = size_t(std::max(volume.dims.x(), 0));
  if (!type || nx < 2 || volume.values.size() != volume.voxelCount()) return std::nullopt;
  const size_t rows = volume.voxelCount() / nx;
  if (rows == 0) return std::nullopt;
  constexpr size_t kPairs = size_t(1) << 20;
  const size_t used = std::clamp<size_t>(kPairs / (nx - 1), 1, rows);
  Correlation asRead, other;
  for (size_t k = 0; k < used; ++k) {
    const float* row = volume.values.data() + (k * rows / used) * nx;
    for (size_t i = 0; i + 1 < nx; ++i) {
      const float a = row[i], b = row[i + 1];
      if (a == b || !std::isfinite(a) || !std::isfinite(b)) continue;  // equal samples are equal in either order
      const double sa = swapped(a, *type), sb = swapped(b, *type);
      if (!std::isfinite(sa) || !std::isfinite(sb)) continue;
      asRead.add(compressed(a, *type), compressed(b, *type));
      other.add(compressed(sa, *type), compressed(sb, *type));
    }
  }
  if (asRead.n < 256) return std::nullopt;
  return ByteOrderEvidence{asRead.value(), other.value()};
}

namespace {

// "the int16 samples look byte-swapped: ...", or "" where they do not.
std::string swapEvidenceText(const ScalarVolume& volume) {
  const std::optional<ByteOrderEvidence> e = byteOrderEvidence(volume);
  // Smooth in the other order and clearly less so as read: real samples give 0.9 or more as read
  // and near 0 swapped; a file in the wrong order the reverse.
  if (!e || !(e->swapped >= 0.8 && e->asRead <= e->swapped - 0.3)) return "";
  ClassicOStream what;
  what.precision(2);
  what << "the " << volume.storedType << " samples look byte-swapped: neighbouring samples correlate " << e->asRead
       << " as read and " << e->swapped << " in the other byte order";
  return what.str();
}

}  // namespace

std::string byteSwapHint(const ScalarVolume& volume) {
  const std::string text = swapEvidenceText(volume);
  return text.empty() ? "" : "; " + text;
}

void warnIfByteSwapped(const ScalarVolume& volume, const std::string& remedy) {
  const std::string text = swapEvidenceText(volume);
  if (!text.empty()) log::warning(volume.source + ": " + text + "; " + remedy);
}

}  // namespace kinvis
