// The isovalue chosen from the data when none is given (issue 14): Otsu's threshold of the value
// histogram lands between the classes of a noisy two-class volume and between the two values of
// a label map; builtins keep their suggested isovalue.
#include <gtest/gtest.h>

#include <random>

#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/volume/iso_choice.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {
namespace {

/// n^3 volume: `inside` (a ball of radius `radius` n) and `outside` means with Gaussian noise sd.
ScalarVolume twoClass(int n, double radius, float inside, float outside, float sd, unsigned seed = 3) {
  ScalarVolume v;
  v.dims = Vec3i(n, n, n);
  v.values.resize(v.voxelCount());
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, sd);
  const double c = 0.5 * (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const bool in = Vec3d(i - c, j - c, k - c).norm() < radius * n;
        v.values[v.linear(i, j, k)] = (in ? inside : outside) + (sd > 0 ? noise(rng) : 0.f);
      }
  v.validate();
  return v;
}

TEST(IsoChoice, NoisyTwoClassVolumeThresholdLiesBetweenTheClassMeans) {
  // Object 412 +- 40 in a background 100 +- 30 (a third of the samples inside).
  const ScalarVolume v = twoClass(40, 0.35, 412.f, 100.f, 30.f);
  const IsoChoice c = chooseIso(v);
  EXPECT_TRUE(c.fromData);
  EXPECT_NE(c.reason.find("Otsu"), std::string::npos) << c.reason;
  // Between the means, and clear of both classes' bulk (each at least 2 sd away).
  EXPECT_GT(c.value, 100 + 2 * 30.0) << c.value;
  EXPECT_LT(c.value, 412 - 2 * 30.0) << c.value;
  EXPECT_DOUBLE_EQ(v.defaultIso(), c.value);
}

TEST(IsoChoice, SmallObjectInALargeBackgroundStillSplitsTheClasses) {
  // 2 % of the samples in the object: the value range's middle would also work here, but the
  // threshold must follow the classes, not the range; an outlier widens the range.
  ScalarVolume v = twoClass(48, 0.17, 1000.f, 0.f, 20.f);
  v.values[0] = 5000.f;  // one bright outlier: the middle of the range (2500) misses the object
  const double iso = chooseIso(v).value;
  EXPECT_GT(iso, 60.0);
  EXPECT_LT(iso, 940.0);
}

TEST(IsoChoice, BinaryLabelMapGivesTheMiddleOfItsValues) {
  ScalarVolume v = twoClass(24, 0.3, 1.f, 0.f, 0.f);
  v.spacing = Vec3d(1, 1, 2);  // anisotropic slices change nothing about the values
  const IsoChoice c = chooseIso(v);
  EXPECT_GT(c.value, 0.0);
  EXPECT_LT(c.value, 1.0);
  EXPECT_NEAR(c.value, 0.5, 0.01);
}

TEST(IsoChoice, BuiltinsKeepTheirSuggestedIsovalue) {
  for (const std::string spec : {"builtin:sphere-field?n=24", "builtin:torus-field?n=24"}) {
    const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec(spec));
    const IsoChoice c = chooseIso(v);
    EXPECT_FALSE(c.fromData) << spec;
    EXPECT_DOUBLE_EQ(c.value, v.suggestedIso) << spec;
  }
}

TEST(IsoChoice, HistogramCountsEverySampleInItsBin) {
  const ScalarVolume v = twoClass(16, 0.3, 1.f, 0.f, 0.f);
  const ValueHistogram h = valueHistogram(v, 20);
  ASSERT_EQ(h.counts.size(), 20u);
  EXPECT_EQ(h.total(), v.voxelCount());
  size_t inside = 0;
  for (float x : v.values) inside += x > 0.5f;
  EXPECT_EQ(h.counts.back(), inside);  // the maximum falls in the last bin
  EXPECT_EQ(h.counts.front(), v.voxelCount() - inside);
  EXPECT_DOUBLE_EQ(h.binLow(20), 1.0);
}

TEST(IsoChoice, ConstantVolumeGivesItsValue) {
  const ScalarVolume v = twoClass(8, 0.3, 3.f, 3.f, 0.f);
  EXPECT_DOUBLE_EQ(chooseIso(v).value, 3.0);
}

}  // namespace
}  // namespace kinvis
