// VolumeInfo (`kinvis info` for volumes): the anatomical axis code of the direction cosines and
// the numbers taken from the volume.
#include <gtest/gtest.h>

#include <cmath>

#include "kinvis/volume/volume_fields.hpp"
#include "kinvis/volume/volume_info.hpp"

namespace kinvis {
namespace {

TEST(VolumeInfo, OrientationCodeNamesWhereEachAxisPointsInLps) {
  EXPECT_EQ(orientationCode(Mat3d::Identity()), "LPS");
  EXPECT_EQ(orientationCode(Vec3d(-1, -1, 1).asDiagonal()), "RAS");  // a RAS+ NIfTI as ITK reads it
  Mat3d coronal;  // i -> left, j -> inferior, k -> anterior
  coronal << 1, 0, 0, 0, 0, -1, 0, -1, 0;
  EXPECT_EQ(orientationCode(coronal), "LIA");
  // Oblique by 20 degrees about z: each axis keeps its dominant direction.
  const double c = std::cos(0.35), s = std::sin(0.35);
  Mat3d oblique;
  oblique << c, -s, 0, s, c, 0, 0, 0, 1;
  EXPECT_EQ(orientationCode(oblique), "LPS");
}

TEST(VolumeInfo, NumbersComeFromTheVolume) {
  ScalarVolume v;
  v.dims = Vec3i(3, 4, 5);
  v.spacing = Vec3d(1, 2, 3);
  v.values.resize(v.voxelCount());
  for (size_t n = 0; n < v.values.size(); ++n) v.values[n] = float(n % 7);
  const VolumeInfo info = describeVolume(v, 7);
  EXPECT_EQ(info.dims, v.dims);
  EXPECT_FLOAT_EQ(info.minValue, 0.f);
  EXPECT_FLOAT_EQ(info.maxValue, 6.f);
  EXPECT_EQ(info.histogram.counts.size(), 7u);
  EXPECT_EQ(info.histogram.total(), v.voxelCount());
  EXPECT_TRUE(info.iso.fromData);
  EXPECT_EQ(info.fieldBytes, VolumeFields::bytesNeeded(v.voxelCount(), v.dims, true));
  EXPECT_LT(info.fieldBytesWithoutHessian, info.fieldBytes);
  EXPECT_FLOAT_EQ(info.bounds.hi.z(), 12.f);
}

}  // namespace
}  // namespace kinvis
