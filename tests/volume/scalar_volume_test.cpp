// ScalarVolume: world <-> index transforms with spacing, origin and direction cosines; validation.
#include <gtest/gtest.h>

#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {
namespace {

ScalarVolume smallVolume() {
  ScalarVolume v;
  v.dims = Vec3i(4, 3, 2);
  v.spacing = Vec3d(0.5, 2.0, 3.0);
  v.origin = Vec3d(10, -5, 1);
  v.direction = Eigen::AngleAxisd(0.7, Vec3d(1, 2, 3).normalized()).toRotationMatrix();
  v.values.assign(v.voxelCount(), 1.f);
  v.source = "test";
  return v;
}

TEST(ScalarVolume, WorldIndexRoundTripHonoursSpacingOriginAndDirection) {
  const ScalarVolume v = smallVolume();
  const Vec3d idx(1.25, 2.0, 0.5);
  const Vec3d w = v.worldFromIndex(idx);
  EXPECT_LT((v.indexFromWorld(w) - idx).norm(), 1e-12);
  // One step along i moves spacing.x world units along the first direction column.
  const Vec3d step = v.worldFromIndex(idx + Vec3d(1, 0, 0)) - w;
  EXPECT_NEAR(step.norm(), 0.5, 1e-12);
  EXPECT_LT((step / 0.5 - v.direction.col(0)).norm(), 1e-12);
  EXPECT_LT((v.worldFromIndex(Vec3d::Zero()) - v.origin).norm(), 1e-12);
}

TEST(ScalarVolume, BoundsContainAllCorners) {
  const ScalarVolume v = smallVolume();
  const Box3 b = v.bounds();
  for (int c = 0; c < 8; ++c) {
    const Vec3d idx((c & 1) ? 3 : 0, (c & 2) ? 2 : 0, (c & 4) ? 1 : 0);
    const Vec3f w = v.worldFromIndex(idx).cast<float>();
    EXPECT_TRUE((w.array() >= b.lo.array() - 1e-4f).all() && (w.array() <= b.hi.array() + 1e-4f).all());
  }
}

TEST(ScalarVolume, ValidateRejectsNanInfAndBadShape) {
  ScalarVolume v = smallVolume();
  EXPECT_NO_THROW(v.validate());
  v.values[v.linear(2, 1, 1)] = std::nanf("");
  try {
    v.validate();
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "voxel 2,1,1");
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos);
  }
  v = smallVolume();
  v.values[0] = INFINITY;
  EXPECT_THROW(v.validate(), InputError);
  v = smallVolume();
  v.values.pop_back();
  EXPECT_THROW(v.validate(), InputError);
  v = smallVolume();
  v.spacing.y() = 0;
  EXPECT_THROW(v.validate(), InputError);
  v = smallVolume();
  v.direction(0, 0) += 0.5;
  EXPECT_THROW(v.validate(), InputError);
}

TEST(BuiltinVolumes, AllBuildAndRejectUnknownKeys) {
  for (const auto& name : builtinVolumeNames()) {
    const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:" + name + "?n=16"));
    EXPECT_EQ(v.dims.x(), 16) << name;
    EXPECT_TRUE(std::isfinite(v.suggestedIso)) << name;
    const auto [lo, hi] = v.valueRange();
    EXPECT_LT(lo, v.suggestedIso) << name;
    EXPECT_GT(hi, v.suggestedIso) << name;
  }
  EXPECT_THROW(makeBuiltinVolume(parseBuiltinSpec("builtin:orbital?nn=3")), InputError);
  EXPECT_THROW(makeBuiltinVolume(parseBuiltinSpec("builtin:torus-field?R=0.3&r=0.5")), InputError);
  EXPECT_THROW(makeBuiltinVolume(parseBuiltinSpec("builtin:capsule-field?r=0.5&l=0.6")), InputError);
  EXPECT_THROW(makeBuiltinVolume(parseBuiltinSpec("builtin:nothing")), InputError);
  // blobs depends on its seed, deterministically.
  const auto a = makeBuiltinVolume(parseBuiltinSpec("builtin:blobs?n=16&seed=3"));
  const auto b = makeBuiltinVolume(parseBuiltinSpec("builtin:blobs?n=16&seed=3"));
  const auto c = makeBuiltinVolume(parseBuiltinSpec("builtin:blobs?n=16&seed=4"));
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, c.values);
}

TEST(BuiltinVolumes, TorusFieldIsDistanceToTheCoreCircle) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:torus-field?n=33&R=0.5&r=0.2"));
  EXPECT_DOUBLE_EQ(v.suggestedIso, 0.2);
  // Index 16 is the centre (world 0); along +x the core circle is at x = 0.5.
  const Vec3d w = v.worldFromIndex(Vec3d(24, 16, 16));
  EXPECT_NEAR(v.at(24, 16, 16), std::fabs(w.x() - 0.5), 1e-6);
}

}  // namespace
}  // namespace kinvis
