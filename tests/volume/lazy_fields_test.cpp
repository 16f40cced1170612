// The fields computed by brick on first read (issue 19): every way of reading a sample gives the
// same bits, the value bounds hold, only the bricks near the chosen level sets are computed, and
// the budget applies to those.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "kinvis/core/error.hpp"
#include "kinvis/core/rng.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {
namespace {

/// Smooth structure plus noise on a rotated, anisotropic grid whose sizes are not multiples of
/// the brick: the edge bricks are partial.
std::shared_ptr<const ScalarVolume> noisyVolume() {
  auto v = std::make_shared<ScalarVolume>();
  v->dims = Vec3i(37, 29, 21);
  v->spacing = Vec3d(0.8, 1.0, 1.7);
  v->origin = Vec3d(-3, 2, 0.5);
  v->direction = Eigen::AngleAxisd(0.4, Vec3d(1, 2, 3).normalized()).toRotationMatrix();
  v->source = "noisy";
  Rng rng(11);
  v->values.resize(v->voxelCount());
  for (int k = 0; k < v->dims.z(); ++k)
    for (int j = 0; j < v->dims.y(); ++j)
      for (int i = 0; i < v->dims.x(); ++i)
        v->values[v->linear(i, j, k)] = float(std::sin(0.3 * i) * std::cos(0.2 * j) + 0.05 * k + 0.2 * rng.normal());
  return v;
}

std::vector<uint32_t> allBricks(const VolumeFields& fields) {
  std::vector<uint32_t> all(size_t(fields.brickDims().prod()));
  for (size_t b = 0; b < all.size(); ++b) all[b] = uint32_t(b);
  return all;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(FieldsByBrick, EveryReadGivesTheSameBits) {
  const auto volume = noisyVolume();
  const VolumeFields full(volume, {});
  full.prepare(allBricks(full));
  ASSERT_TRUE(full.hasHessian());
  ASSERT_EQ(full.bricksComputed(), size_t(full.brickDims().prod()));
  const VolumeFields lazy(volume, {});
  const Vec3i d = volume->dims;

  // Samples evaluated one by one, and the ray caster's sweep, keep nothing and agree with the bricks.
  size_t mismatched = 0;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) mismatched += !sameBits(lazy.peekValue(i, j, k), full.valueAt(i, j, k));
  EXPECT_EQ(mismatched, 0u);
  size_t swept = 0;
  lazy.sweep([&](const Vec3i& lo, const Vec3i& hi, const float* fg) {
    size_t bad = 0, n = 0;
    for (int k = lo.z(); k < hi.z(); ++k)
      for (int j = lo.y(); j < hi.y(); ++j)
        for (int i = lo.x(); i < hi.x(); ++i, fg += 4, ++n) {
          const Vec3f g = full.gradientAt(i, j, k);
          bad += !sameBits(fg[0], full.valueAt(i, j, k)) || !sameBits(fg[1], g.x()) || !sameBits(fg[2], g.y()) ||
                 !sameBits(fg[3], g.z());
        }
#pragma omp critical
    mismatched += bad, swept += n;
  });
  EXPECT_EQ(mismatched, 0u);
  EXPECT_EQ(swept, volume->voxelCount());
  Rng rng(3);
  const Box3 box = volume->bounds();
  std::vector<Vec3f> points;
  for (int s = 0; s < 400; ++s)
    points.push_back(box.lo + Vec3f(rng.uniform(), rng.uniform(), rng.uniform()).cwiseProduct(box.hi - box.lo));
  for (const Vec3f& p : points) {
    float fa, fb, ha[6], hb[6];
    Vec3f ga, gb;
    full.sample(p, fa, ga, ha);
    lazy.peekSample(p, fb, gb, hb);
    ASSERT_TRUE(sameBits(fa, fb) && ga == gb) << p.transpose();
    for (int c = 0; c < 6; ++c) ASSERT_TRUE(sameBits(ha[c], hb[c])) << c;
  }
  EXPECT_EQ(lazy.bricksComputed(), 0u) << "peeks and sweeps keep no brick";
  EXPECT_EQ(lazy.bytes(), VolumeFields(volume, {}).bytes());

  // Bricks computed on first read, in any order, hold the same values.
  for (auto it = points.rbegin(); it != points.rend(); ++it) {
    float fa, fb, ha[6], hb[6];
    Vec3f ga, gb;
    full.sample(*it, fa, ga, ha);
    lazy.sample(*it, fb, gb, hb);
    ASSERT_TRUE(sameBits(fa, fb) && ga == gb);
    for (int c = 0; c < 6; ++c) ASSERT_TRUE(sameBits(ha[c], hb[c]));
  }
  EXPECT_GT(lazy.bricksComputed(), 0u);
}

// Reads past the grid take the edge sample: a volume padded with copies of its edge samples has
// the same fields, bit for bit, at the same samples, up to the grid's faces and corners.
TEST(FieldsByBrick, ReadsPastTheGridTakeItsEdgeSamples) {
  const auto volume = noisyVolume();
  constexpr int kPad = 5;  // more than the kernels' radius at scale 1
  auto padded = std::make_shared<ScalarVolume>(*volume);
  const Vec3i d = volume->dims;
  padded->dims = d + Vec3i::Constant(2 * kPad);
  padded->values.resize(padded->voxelCount());
  for (int k = 0; k < padded->dims.z(); ++k)
    for (int j = 0; j < padded->dims.y(); ++j)
      for (int i = 0; i < padded->dims.x(); ++i)
        padded->values[padded->linear(i, j, k)] =
            volume->at(std::clamp(i - kPad, 0, d.x() - 1), std::clamp(j - kPad, 0, d.y() - 1),
                       std::clamp(k - kPad, 0, d.z() - 1));
  const VolumeFields fields(volume, {}), reference(padded, {});
  size_t mismatched = 0;
  fields.sweep([&](const Vec3i& lo, const Vec3i& hi, const float* fg) {
    size_t bad = 0;
    for (int k = lo.z(); k < hi.z(); ++k)
      for (int j = lo.y(); j < hi.y(); ++j)
        for (int i = lo.x(); i < hi.x(); ++i, fg += 4) {
          const Vec3f g = reference.gradientAt(i + kPad, j + kPad, k + kPad);
          bad += !sameBits(fg[0], reference.valueAt(i + kPad, j + kPad, k + kPad)) || !sameBits(fg[1], g.x()) ||
                 !sameBits(fg[2], g.y()) || !sameBits(fg[3], g.z());
        }
#pragma omp critical
    mismatched += bad;
  });
  EXPECT_EQ(mismatched, 0u);
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i)
        mismatched += !sameBits(fields.peekValue(i, j, k), reference.valueAt(i + kPad, j + kPad, k + kPad));
  EXPECT_EQ(mismatched, 0u);
  // Not every sample is the same: the comparison can fail.
  EXPECT_NE(reference.valueAt(kPad, kPad, kPad), reference.valueAt(kPad + 1, kPad, kPad));
}

TEST(FieldsByBrick, TheValueRangeIsTakenOnceAndOnlyForTheirOwnVolume) {
  const auto volume = noisyVolume();
  const VolumeFields fields(volume, {});
  EXPECT_EQ(fields.valueRange(), volume->valueRange());
  EXPECT_EQ(valueRangeOf(*volume, &fields), volume->valueRange());
  // Another volume on the same grid, or no fields: its own samples' range.
  ScalarVolume other = *volume;
  for (float& v : other.values) v = 2 * v + 5;
  EXPECT_EQ(valueRangeOf(other, &fields), other.valueRange());
  EXPECT_NE(valueRangeOf(other, &fields), fields.valueRange());
  EXPECT_EQ(valueRangeOf(other, nullptr), other.valueRange());
}

TEST(FieldsByBrick, EachBrickBoundHoldsItsSmoothedValues) {
  const auto volume = noisyVolume();
  const VolumeFields fields(volume, {});
  const Vec3i d = volume->dims;
  size_t outside = 0;
  for (int k = 0; k + 1 < d.z(); ++k)
    for (int j = 0; j + 1 < d.y(); ++j)
      for (int i = 0; i + 1 < d.x(); ++i) {
        const auto [lo, hi] = fields.brickBound(fields.brickOfCell(i, j, k));
        float f[8];
        fields.cellCorners(i, j, k, f);
        for (float v : f) outside += v < lo || v > hi;
      }
  EXPECT_EQ(outside, 0u);
}

// One level set of a 128^3 field: only the bricks around it are computed, and their bytes are a
// fraction of the whole grid's. The particles keep to them while they move.
TEST(FieldsByBrick, OnlyTheBricksNearTheLevelSetAreComputed) {
  const auto volume = std::make_shared<const ScalarVolume>(makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=128")));
  auto domain = std::make_shared<VolumeDomain>(volume, ParticleTransferFunction::narrow({0.5}, 1e-4));
  const VolumeFields& fields = domain->fields();
  const size_t total = size_t(fields.brickDims().prod());
  const size_t computed = fields.bricksComputed();
  EXPECT_GT(computed, 0u);
  EXPECT_LT(computed, total * 35 / 100) << computed << " of " << total;
  EXPECT_LT(fields.bytes(), VolumeFields::bytesNeeded(volume->voxelCount(), volume->dims, true) * 35 / 100);
  SimulationOptions options;
  options.particles = 3000;
  Simulation sim(domain, options);
  for (int s = 0; s < 40; ++s) sim.step();
  EXPECT_LE(fields.bricksComputed(), computed + computed / 10) << "the particles stay near their bricks";
  for (size_t i = 0; i < sim.particles().size(); ++i)
    ASSERT_LT(domain->surfaceDistance(sim.particles(), i), 0.05 * fields.voxel());
}

// The budget is checked against the bricks a level set needs: one that the whole grid's fields
// with the Hessian would exceed runs with the Hessian; one the level set's bricks exceed is one clear error.
TEST(FieldsByBrick, TheBudgetAppliesToTheBricksTheLevelSetsNeed) {
  const auto volume = std::make_shared<const ScalarVolume>(makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=128")));
  const size_t whole = VolumeFields::bytesNeeded(volume->voxelCount(), volume->dims, false);
  FieldOptions options;
  options.maxMemoryBytes = whole;  // the whole grid with the Hessian would not fit
  ASSERT_GT(VolumeFields::bytesNeeded(volume->voxelCount(), volume->dims, true), options.maxMemoryBytes);
  const VolumeDomain domain(volume, ParticleTransferFunction::narrow({0.5}, 1e-4), options);
  EXPECT_TRUE(domain.fields().hasHessian());
  EXPECT_LE(domain.fields().bytes(), options.maxMemoryBytes);
  options.maxMemoryBytes = 1 << 20;
  try {
    VolumeDomain(volume, ParticleTransferFunction::narrow({0.5}, 1e-4), options);
    FAIL() << "expected the budget to be refused";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("near the chosen level sets need"), std::string::npos) << what;
    EXPECT_NE(what.find("budget of 1 MiB"), std::string::npos) << what;
  }
}

TEST(FieldsByBrick, MemoryBudgetIsEnforced) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=32"));
  FieldOptions opt;
  opt.maxMemoryBytes = 1 << 16;
  {
    const VolumeFields fields(v, opt);
    EXPECT_THROW(fields.prepare(allBricks(fields)), InputError);
    EXPECT_EQ(fields.bricksComputed(), 0u) << "nothing is computed when the bricks do not fit";
  }
  // A budget with room for value + gradient of every brick but not the Hessian drops the Hessian.
  opt.maxMemoryBytes = VolumeFields::bytesNeeded(v.voxelCount(), v.dims, false);
  const VolumeFields fields(v, opt);
  fields.prepare(allBricks(fields));
  EXPECT_FALSE(fields.hasHessian());
  EXPECT_LE(fields.bytes(), opt.maxMemoryBytes);
  opt.scale = -1;
  EXPECT_THROW(VolumeFields(v, opt), InputError);
}

}  // namespace
}  // namespace kinvis
