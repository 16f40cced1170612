#pragma once
// A regular grid of scalar samples (DESIGN.md "Dataset"): the data the volume half of the paper works
// on (Sec. IV-A, IV-D). Values are stored as float, x fastest. World frame:
//   world = origin + direction * (index .* spacing)
// with index (i, j, k) in voxel units (voxel centres at integers), spacing in world units per voxel
// and direction the 3x3 matrix of direction cosines (columns = world directions of the i, j, k axes).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// A scalar volume with its world placement.
struct ScalarVolume {
  Vec3i dims{0, 0, 0};                     ///< samples along i, j, k
  Vec3d spacing{1, 1, 1};                  ///< world units per voxel along i, j, k (all > 0)
  Vec3d origin{0, 0, 0};                   ///< world position of voxel (0, 0, 0)
  Mat3d direction{Mat3d::Identity()};      ///< direction cosines (orthonormal columns)
  std::vector<float> values;               ///< dims.prod() samples, x fastest, then y, then z
  std::string source;                      ///< file or builtin spec it came from (for messages)
  std::string storedType;                  ///< sample type in the source: uint8 int16 float32 ...; "" = unknown
  double suggestedIso = std::numeric_limits<double>::quiet_NaN();  ///< default isovalue, NaN = none
  /// The file gave an anatomical orientation (NIfTI qform/sform code > 0, NRRD `space`, DICOM):
  /// world is then LPS (+x patient's left, +y posterior, +z superior), as ITK gives it.
  bool oriented = false;

  /// Number of samples.
  size_t voxelCount() const { return size_t(dims.x()) * size_t(dims.y()) * size_t(dims.z()); }
  /// Linear index of sample (i, j, k).
  size_t linear(int i, int j, int k) const {
    return (size_t(k) * size_t(dims.y()) + size_t(j)) * size_t(dims.x()) + size_t(i);
  }
  /// Sample (i, j, k) (no bounds check).
  float at(int i, int j, int k) const { return values[linear(i, j, k)]; }

  /// World position of a (fractional) index, world units.
  Vec3d worldFromIndex(const Vec3d& index) const {
    return origin + direction * index.cwiseProduct(spacing);
  }
  /// Fractional index of a world position (inverse of worldFromIndex).
  Vec3d indexFromWorld(const Vec3d& world) const {
    return (direction.transpose() * (world - origin)).cwiseQuotient(spacing);
  }
  /// Box around the eight corner samples, world units.
  Box3 bounds() const;
  /// Smallest spacing, world units (the "voxel" used for tolerances).
  double minSpacing() const { return spacing.minCoeff(); }
  /// Smallest and largest value.
  std::pair<float, float> valueRange() const;
  /// True for a segmentation: at most 16 distinct values, all integers.
  bool looksLikeLabelMap() const;
  /// Isovalue to use when none is given: suggestedIso, else Otsu's threshold of the values
  /// (chooseIso in iso_choice.hpp, which also says why).
  double defaultIso() const;

  /// Throws InputError(source, ...) for dims < 2, non-positive spacing, non-orthonormal direction,
  /// a value count that does not match dims, or a NaN/Inf sample (naming its index).
  void validate() const;
};

}  // namespace kinvis
