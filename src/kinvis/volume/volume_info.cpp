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
  // The volume outlives the fields made here: they share it without owning it.
  const VolumeFields fields(std::shared_ptr<const ScalarVolume>(&volume, [](const ScalarVolume*) {}), FieldOptions{});
  info.bricks = size_t(fields.brickDims().prod());
  info.isoBricks = fields.bricksMeeting(info.iso.value, info.iso.value).size();
  info.isoBytes = fields.bytesFor(info.isoBricks, true);
  info.isoBytesWithoutHessian = fields.bytesFor(info.isoBricks, false);
  return info;
}

}  // namespace kinvis
