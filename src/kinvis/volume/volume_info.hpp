#pragma once
// What kinvis sees in a volume before it runs (`kinvis info`, issue 14): grid and placement,
// value range and histogram, the isovalue it would choose, and the memory its fields need.
#include <cstddef>
#include <string>

#include "kinvis/core/types.hpp"
#include "kinvis/volume/iso_choice.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// Numbers describing a loaded volume.
struct VolumeInfo {
  Vec3i dims{0, 0, 0};                 ///< samples along i, j, k
  Vec3d spacing{1, 1, 1};              ///< world units per voxel
  Vec3d origin{0, 0, 0};               ///< world position of voxel (0, 0, 0)
  Mat3d direction{Mat3d::Identity()};  ///< direction cosines (columns: world axes of i, j, k)
  std::string orientation;             ///< axis code in ITK's LPS world, e.g. "LPS", "RAS"
  Box3 bounds;                         ///< world box of the sample centres
  float minValue = 0, maxValue = 0;    ///< value range, scalar units
  ValueHistogram histogram;            ///< for display (a few tens of bins)
  IsoChoice iso;                       ///< what kinvis uses without --iso / --ptf
  size_t fieldBytes = 0;               ///< derived fields with the Hessian (VolumeFields::bytesNeeded)
  size_t fieldBytesWithoutHessian = 0; ///< the whole grid without the Hessian (differenced)
  size_t bricks = 0;                   ///< bricks of the fields (VolumeFields::kBrickCells cells on an edge)
  size_t isoBricks = 0;                ///< bricks the level set at iso.value may cross: what its particles need
  size_t isoBytes = 0;                 ///< those bricks' fields with the Hessian
  size_t isoBytesWithoutHessian = 0;   ///< and without
};

/// Describes volume, its histogram in `bins` bins.
VolumeInfo describeVolume(const ScalarVolume& volume, int bins = 20);

/// The anatomical axis code of direction cosines in an LPS world (ITK's: +x left, +y posterior,
/// +z superior): for each index axis the letter of the world direction it points to most, e.g.
/// identity = "LPS", a NIfTI in RAS+ read by ITK = "RAS".
std::string orientationCode(const Mat3d& direction);

}  // namespace kinvis
