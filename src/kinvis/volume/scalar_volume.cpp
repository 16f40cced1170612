#include "kinvis/volume/scalar_volume.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/volume/byte_order.hpp"
#include "kinvis/volume/iso_choice.hpp"

namespace kinvis {

Box3 ScalarVolume::bounds() const {
  Box3 box;
  const Vec3d hi = (dims - Vec3i::Ones()).cast<double>();
  for (int c = 0; c < 8; ++c) {
    const Vec3d idx((c & 1) ? hi.x() : 0.0, (c & 2) ? hi.y() : 0.0, (c & 4) ? hi.z() : 0.0);
    box.extend(worldFromIndex(idx).cast<float>());
  }
  return box;
}

std::pair<float, float> ScalarVolume::valueRange() const {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  const std::ptrdiff_t n = std::ptrdiff_t(values.size());
  const float* v = values.data();
#pragma omp parallel for simd reduction(min : lo) reduction(max : hi) schedule(static) if (n >= std::ptrdiff_t(kParallelMin))
  for (std::ptrdiff_t i = 0; i < n; ++i) lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
  return {lo, hi};
}

double ScalarVolume::defaultIso() const { return chooseIso(*this).value; }

void ScalarVolume::validate() const {
  if (dims.minCoeff() < 2)
    throw InputError(source, "dims", "expected at least 2 samples along each axis, got " +
                                         std::to_string(dims.x()) + "x" + std::to_string(dims.y()) +
                                         "x" + std::to_string(dims.z()));
  if (!(spacing.minCoeff() > 0) || !spacing.allFinite())
    throw InputError(source, "spacing", "expected positive finite voxel spacing");
  if (!origin.allFinite()) throw InputError(source, "origin", "expected a finite origin");
  if (!direction.allFinite() ||
      (direction.transpose() * direction - Mat3d::Identity()).cwiseAbs().maxCoeff() > 1e-3)
    throw InputError(source, "direction", "expected orthonormal direction cosines");
  if (values.size() != voxelCount())
    throw InputError(source, "", "expected " + std::to_string(voxelCount()) + " samples, got " +
                                     std::to_string(values.size()));
  for (size_t n = 0; n < values.size(); ++n) {
    if (!std::isfinite(values[n])) {
      const size_t nx = size_t(dims.x()), ny = size_t(dims.y());
      throw InputError(source, "voxel " + std::to_string(n % nx) + "," +
                                   std::to_string((n / nx) % ny) + "," + std::to_string(n / (nx * ny)),
                       "expected finite values, found " + std::string(std::isnan(values[n]) ? "NaN" : "Inf") +
                           byteSwapHint(*this));
    }
  }
}

bool ScalarVolume::looksLikeLabelMap() const {
  std::vector<float> seen;
  for (float v : values) {
    if (v != std::floor(v)) return false;
    if (std::find(seen.begin(), seen.end(), v) != seen.end()) continue;
    if (seen.size() == 16) return false;
    seen.push_back(v);
  }
  return !seen.empty();
}

}  // namespace kinvis
