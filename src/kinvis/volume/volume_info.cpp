#include "kinvis/volume/volume_info.hpp"

#include <cmath>

#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {

std::string orientationCode(const Mat3d& direction) {
  static const char kPositive[3] = {'L', 'P', 'S'}, kNegative[3] = {'R', 'A', 'I'};
  std::string code;
  for (int a = 0; a < 3; ++a) {
    int w = 0;
    for (int c = 1; c < 3; ++c)
      if (std::abs(direction(c, a)) > std::abs(direction(w, a))) w = c;
    code += direction(w, a) >= 0 ? kPositive[w] : kNegative[w];
  }
  return code;
}

VolumeInfo describeVolume(const ScalarVolume& volume, int bins) {
  VolumeInfo info;
  info.dims = volume.dims;
  info.spacing = volume.spacing;
  info.origin = volume.origin;
  info.direction = volume.direction;
  info.orientation = orientationCode(volume.direction);
  info.bounds = volume.bounds();
  const auto [lo, hi] = volume.valueRange();
  info.minValue = lo, info.maxValue = hi;
  info.histogram = valueHistogram(volume, bins);
  info.iso = chooseIso(volume);
  info.fieldBytes = VolumeFields::bytesNeeded(volume.voxelCount(), volume.dims, true);
  info.fieldBytesWithoutHessian = VolumeFields::bytesNeeded(volume.voxelCount(), volume.dims, false);
  return info;
}

}  // namespace kinvis
