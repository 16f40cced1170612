// Derivative fields (Gaussian derivative kernels) and level-set curvature (Kindlmann et al. 2003).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/core/rng.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/volume/level_set_curvature.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {
namespace {

// A quadratic field: the kernels are exact on it, so gradient and Hessian must be too.
double quadratic(const Vec3d& p) {
  return 0.3 * p.x() * p.x() - 0.2 * p.y() * p.y() + 0.5 * p.z() * p.z() + 0.4 * p.x() * p.y() -
         0.1 * p.y() * p.z() + 0.7 * p.x() - 0.3 * p.z();
}
Vec3d quadraticGradient(const Vec3d& p) {
  return {0.6 * p.x() + 0.4 * p.y() + 0.7, -0.4 * p.y() + 0.4 * p.x() - 0.1 * p.z(), p.z() - 0.1 * p.y() - 0.3};
}

TEST(VolumeFields, ExactDerivativesOfAQuadraticOnARotatedAnisotropicGrid) {
  ScalarVolume v = sampleVolume(quadratic, Vec3i(20, 16, 12), Vec3d(0.1, 0.15, 0.25), Vec3d(-1, -1, -1), "quad");
  v.direction = Eigen::AngleAxisd(0.5, Vec3d(0.3, -1, 2).normalized()).toRotationMatrix();
  for (int k = 0; k < v.dims.z(); ++k)  // resample in the rotated frame
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i) v.values[v.linear(i, j, k)] = float(quadratic(v.worldFromIndex(Vec3d(i, j, k))));
  for (bool hessian : {true, false}) {
    FieldOptions opt;
    opt.hessian = hessian;
    const VolumeFields fields(v, opt);
    Rng rng(3);
    for (int s = 0; s < 50; ++s) {
      // Interior points (kernel support stays off the clamped border).
      const Vec3d idx(6 + rng.uniform() * 7, 6 + rng.uniform() * 3, 5 + rng.uniform() * 1.5);
      const Vec3d w = v.worldFromIndex(idx);
      float f, h[6];
      Vec3f g;
      fields.sample(w.cast<float>(), f, g);
      fields.sampleHessian(w.cast<float>(), h);
      EXPECT_LT((g.cast<double>() - quadraticGradient(w)).norm(), 2e-3);
      // The one-pass sample gives exactly the two separate ones.
      float f1, h1[6];
      Vec3f g1;
      fields.sample(w.cast<float>(), f1, g1, h1);
      EXPECT_EQ(f1, f);
      EXPECT_EQ(g1, g);
      for (int c = 0; c < 6; ++c) EXPECT_EQ(h1[c], h[c]) << c;
      const double ex[6] = {0.6, 0.4, 0.0, -0.4, -0.1, 1.0};
      for (int c = 0; c < 6; ++c) EXPECT_NEAR(h[c], ex[c], 5e-3) << c;
    }
    EXPECT_EQ(fields.hasHessian(), hessian);  // decided by the first brick computed
  }
}

TEST(VolumeFields, ParsesMemorySizes) {
  EXPECT_EQ(parseByteSize("800M"), size_t(800) << 20);
  EXPECT_EQ(parseByteSize("1.5G"), size_t(3) << 29);
  EXPECT_EQ(parseByteSize("2GiB"), size_t(2) << 30);
  EXPECT_EQ(parseByteSize("4096"), size_t(4096));
  for (const char* bad : {"", "0", "-1G", "12Q", "G", "1.5GG"}) EXPECT_THROW(parseByteSize(bad), InputError) << bad;
}

TEST(LevelSetCurvature, SphereFieldIsUmbilicWithCurvatureOneOverR) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=64"));
  const VolumeFields fields(v, {});
  Rng rng(5);
  for (int s = 0; s < 50; ++s) {
    const Vec3f dir = Vec3f(float(rng.normal()), float(rng.normal()), float(rng.normal())).normalized();
    const Vec3f p = 0.6f * dir;
    float f, h[6];
    Vec3f g;
    fields.sample(p, f, g);
    fields.sampleHessian(p, h);
    const LevelSetFrame fr = levelSetFrame(g, h, 1e-3f / fields.voxel());
    EXPECT_GT(fr.normal.dot(dir), 0.999f);
    EXPECT_NEAR(fr.k1, 1 / 0.6f, 0.02f / 0.6f);
    EXPECT_NEAR(fr.k2, 1 / 0.6f, 0.02f / 0.6f);
    EXPECT_LT(fr.anisotropy, 0.05f);  // umbilic: the direction is undefined
    EXPECT_NEAR(fr.dir1.dot(fr.normal), 0.f, 1e-4f);
  }
}

// Issue 4: on builtin:torus-field at 128^3 the first principal direction's median error <= 1 deg
// and the curvatures within 2%.
TEST(LevelSetCurvature, TorusField128MatchesTheAnalyticCurvature) {
  const double R = 0.55, r = 0.25;
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:torus-field?n=128"));
  const VolumeFields fields(v, {});
  Rng rng(9);
  std::vector<double> angles;
  int curvatureOk = 0;
  const int samples = 400;
  for (int s = 0; s < samples; ++s) {
    const double th = 6.283185307 * rng.uniformDouble(), ph = 6.283185307 * rng.uniformDouble();
    const Vec3d p((R + r * std::cos(th)) * std::cos(ph), (R + r * std::cos(th)) * std::sin(ph), r * std::sin(th));
    const TorusCurvature truth = torusCurvatureAt(p, R, r);
    float f, h[6];
    Vec3f g;
    fields.sample(p.cast<float>(), f, g);
    fields.sampleHessian(p.cast<float>(), h);
    const LevelSetFrame fr = levelSetFrame(g, h, 1e-3f / fields.voxel());
    const double c = std::min(1.0, std::fabs(fr.dir1.cast<double>().dot(truth.dir1)));
    angles.push_back(std::acos(c) * 180 / 3.14159265358979);
    const double tol = 0.02 * std::fabs(truth.k1);
    if (std::fabs(fr.k1 - truth.k1) <= tol && std::fabs(fr.k2 - truth.k2) <= tol) ++curvatureOk;
    const double a1 = std::fabs(truth.k1), a2 = std::fabs(truth.k2);
    EXPECT_NEAR(fr.anisotropy, (a1 - a2) / (a1 + a2), 0.02);
  }
  std::nth_element(angles.begin(), angles.begin() + samples / 2, angles.end());
  EXPECT_LE(angles[samples / 2], 1.0);
  EXPECT_GE(curvatureOk, samples * 95 / 100);
}

}  // namespace
}  // namespace kinvis
