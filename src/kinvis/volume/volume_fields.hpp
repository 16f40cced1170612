#pragma once
// Smooth reconstruction of a scalar volume and its derivatives (issue 4 "Fields and curvature"):
// the value, gradient and Hessian come from separable Gaussian derivative kernels (sigma = scale x
// the smallest spacing, in world units, so anisotropic grids smooth the same world-space amount)
// and are sampled trilinearly. Gradient and Hessian are in the world frame (1/world units,
// 1/world units^2), so callers never see index space.
//
// Memory follows the level sets, not the grid (issue 19, docs/volumes.md "Fields by brick"): the
// grid's cells are cut into bricks of 16^3, and a brick's samples are computed only when something
// reads them, then kept. VolumeDomain asks up front for the bricks its particle transfer function
// can reach (prepare), which is where the --max-memory budget is checked; each brick carries a
// bound on the smoothed values inside it, read from the samples, so that bricks no level set of
// interest crosses are never computed. The ray caster reads every sample once through sweep(),
// which stores nothing. Every path computes a sample with the same arithmetic, so a value is the
// same bit for bit whichever path gave it.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "kinvis/core/large_memory.hpp"
#include "kinvis/core/types.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// How to build VolumeFields.
struct FieldOptions {
  double scale = 1.0;                      ///< Gaussian sigma in units of the smallest spacing (> 0)
  size_t maxMemoryBytes = size_t(3) << 30;  ///< budget for the derived fields (--max-memory)
  bool hessian = true;                     ///< store the Hessian when it fits the budget
  /// Label maps (ScalarVolume::looksLikeLabelMap) are smoothed by at least one voxel along every
  /// axis: their level sets are staircases otherwise, terraced along thick slices.
  bool smoothLabelMaps = true;
};

/// Parses a memory size for --max-memory: a number with an optional K, M, G or T suffix (powers
/// of 1024, optional trailing "B" or "iB"), e.g. "1.5G", "800M", "2147483648". ParameterError(parameter, ...)
/// for anything else or a size of 0.
size_t parseByteSize(const std::string& text, const std::string& parameter = "max_memory");

/// Throws InputError(source, ...) when a volume of `dims` samples could not be held at all: its
/// samples (4 bytes each) and the fields' brick tables against the physical memory, or the
/// address-space limit (ulimit -v) when that is lower.
/// Callable with a header's dims before any sample is read, so such a scan is refused at once.
void checkVolumeFitsMemory(const std::string& source, const Vec3i& dims);

/// Grid samples beyond a region that the fields inside it read, along each axis: the derivative
/// kernels' radius at `scale` (label maps at least 1), plus one for a Hessian differenced from the
/// gradient. A piece of a volume with this many ghost layers has the whole volume's fields inside.
int fieldMarginSamples(double scale);

class VolumeFields;

/// The value range of `volume`: the one its fields took (VolumeFields::valueRange) when `fields`
/// are those of this very volume, else ScalarVolume::valueRange, a pass over its samples.
std::pair<float, float> valueRangeOf(const ScalarVolume& volume, const VolumeFields* fields);

/// Value + gradient (+ Hessian) of a volume, computed by brick on first read, sampled at world
/// positions. Safe to read from many threads at once (a brick is computed once, under
/// std::call_once, and published with release/acquire).
class VolumeFields {
 public:
  static constexpr int kBrickCells = 16;               ///< cells along each edge of a brick
  static constexpr int kBrickSamples = kBrickCells + 1;  ///< samples stored along each edge

  /// Checks the volume and the options and bounds each brick's values; computes no field yet.
  /// Throws InputError for an invalid volume and ParameterError("scale", ...) for a bad scale.
  VolumeFields(std::shared_ptr<const ScalarVolume> volume, const FieldOptions& options);
  /// The same on a copy of `volume`.
  VolumeFields(const ScalarVolume& volume, const FieldOptions& options);
  VolumeFields(const VolumeFields&) = delete;
  VolumeFields& operator=(const VolumeFields&) = delete;

  /// Bytes the fields of a whole grid of `voxels` samples would need (with or without Hessian):
  /// the most they can take.
  static size_t bytesNeeded(size_t voxels, const Vec3i& dims, bool hessian);

  /// Bytes that `bricks` computed bricks and the tables take, with or without the Hessian.
  size_t bytesFor(size_t bricks, bool hessian) const { return bricks * brickFloats(hessian) * sizeof(float) + tableBytes(); }
  /// Bricks (their index, brickIndex) whose smoothed values may meet [lo, hi].
  std::vector<uint32_t> bricksMeeting(double lo, double hi) const;
  /// Computes the given bricks in parallel (those not computed yet). The first call decides
  /// whether the Hessian is stored: when everything computed so far and these bricks fit the
  /// budget with it. Throws ParameterError("max_memory", ...) naming the volume when they do not
  /// fit even without it; nothing is computed then.
  void prepare(const std::vector<uint32_t>& bricks) const;

  /// Smoothed value f and world gradient g at world position p (clamped to the grid).
  inline void sample(const Vec3f& p, float& f, Vec3f& g) const;
  /// Hessian at p, world frame, as xx, xy, xz, yy, yz, zz (1/world units^2). Interpolated from the
  /// stored Hessian, or central differences of the gradient when the budget left it out.
  void sampleHessian(const Vec3f& p, float h[6]) const;
  /// Value, gradient and Hessian at p: the same values as the two samples above, with the cell
  /// located once.
  inline void sample(const Vec3f& p, float& f, Vec3f& g, float h[6]) const;
  /// The same values as sample(p, f, g, h), but a brick not yet computed is not computed and kept:
  /// the cell's eight samples are evaluated on their own (for sparse reads over the whole grid),
  /// with the Hessian from the kernels even where the budget leaves it out of the bricks.
  void peekSample(const Vec3f& p, float& f, Vec3f& g, float h[6]) const;
  /// Value of grid sample (i, j, k).
  float valueAt(int i, int j, int k) const { return sampleData(i, j, k)[0]; }
  /// World gradient at grid sample (i, j, k).
  Vec3f gradientAt(int i, int j, int k) const {
    const float* c = sampleData(i, j, k);
    return {c[1], c[2], c[3]};
  }
  /// Values (and world gradients, when g is given) of the eight corners of grid cell (i, j, k),
  /// corner c at (i + (c & 1), j + (c >> 1 & 1), k + (c >> 2)), all read from the cell's brick.
  void cellCorners(int i, int j, int k, float f[8], Vec3f* g = nullptr) const {
    const int c[3] = {i, j, k};
    const float* data = cellData(c);  // first: computing a brick may decide the layout
    const size_t stride = hasHessian() ? 10 : 4;
    for (int q = 0; q < 8; ++q) {
      const float* s = data + stride * ((size_t(q >> 2) * kBrickSamples + size_t((q >> 1) & 1)) * kBrickSamples + size_t(q & 1));
      f[q] = s[0];
      if (g) g[q] = Vec3f(s[1], s[2], s[3]);
    }
  }
  /// valueAt without computing and keeping the brick when it is not computed yet.
  float peekValue(int i, int j, int k) const;

  /// Value and gradient of every grid sample, handed over box by box (f, gx, gy, gz per sample,
  /// x fastest within the box [lo, hi)), from several threads at once and with nothing kept: how
  /// the ray caster reads the whole field.
  void sweep(const std::function<void(const Vec3i& lo, const Vec3i& hi, const float* fg)>& box) const {
    sweep(0, dims_.z(), box);
  }
  /// sweep() over the slices [zFrom, zTo) alone: a caller can take the grid slab by slab.
  /// Boxes are kSweepSlices thick from zFrom, so slabs of a multiple of it waste no thin box.
  static constexpr int kSweepSlices = 8;
  void sweep(int zFrom, int zTo, const std::function<void(const Vec3i& lo, const Vec3i& hi, const float* fg)>& box) const;

  /// Fractional index of a world position.
  Vec3f indexFromWorld(const Vec3f& p) const { return indexFromWorld_ * (p - origin_); }
  /// World position of a fractional index.
  Vec3f worldFromIndex(const Vec3f& q) const { return origin_ + worldFromIndex_ * q; }
  /// Samples along each axis.
  const Vec3i& dims() const { return dims_; }
  /// Smallest spacing, world units (the voxel used for tolerances).
  float voxel() const { return voxel_; }
  /// Product of the spacings: the world volume of one cell.
  double cellVolume() const { return cellVolume_; }
  /// True when the Hessian is stored (else it is differenced from the gradient). Decided by the
  /// first prepare or the first brick computed.
  bool hasHessian() const { return hessianMode() == 1; }
  /// Bytes held by the fields: the computed bricks and the brick tables.
  size_t bytes() const { return brickBytesHeld_.load() + tableBytes(); }
  /// Bricks along each axis.
  const Vec3i& brickDims() const { return brickDims_; }
  /// Linear index of brick (bi, bj, bk).
  uint32_t brickIndex(int bi, int bj, int bk) const {
    return uint32_t((size_t(bk) * size_t(brickDims_.y()) + size_t(bj)) * size_t(brickDims_.x()) + size_t(bi));
  }
  /// The brick that holds grid cell (i, j, k) (its lower corner sample), and the brick that grid
  /// sample (i, j, k) is read from.
  uint32_t brickOfCell(int i, int j, int k) const {
    return brickIndex(i / kBrickCells, j / kBrickCells, k / kBrickCells);
  }
  /// Brick (bi, bj, bk) of linear brick index b.
  Vec3i brickCoords(uint32_t b) const {
    const uint32_t nx = uint32_t(brickDims_.x()), ny = uint32_t(brickDims_.y());
    return Vec3i(int(b % nx), int((b / nx) % ny), int(b / (nx * ny)));
  }
  /// The brick grid sample (i, j, k) is read from: the one whose cells start at or before it (the
  /// last sample along an axis belongs to the last brick).
  Vec3i brickOfSample(int i, int j, int k) const {
    return Vec3i(std::min(i / kBrickCells, brickDims_.x() - 1), std::min(j / kBrickCells, brickDims_.y() - 1),
                 std::min(k / kBrickCells, brickDims_.z() - 1));
  }
  /// Bound on the smoothed values in brick b (its 17^3 samples and every point between them).
  std::pair<float, float> brickBound(uint32_t b) const { return {boundLo_[b], boundHi_[b]}; }
  /// True when brick b is computed.
  bool brickComputed(uint32_t b) const { return bricks_[b].load(std::memory_order_acquire) != nullptr; }
  /// Bricks computed so far.
  size_t bricksComputed() const { return bricksComputed_.load(); }
  /// Gaussian sigma per index axis, voxels.
  const Vec3d& sigmaVoxels() const { return sigma_; }
  /// The volume the fields are of.
  const ScalarVolume& volume() const { return *volume_; }
  /// Its smallest and largest sample (ScalarVolume::valueRange), taken once when the fields were
  /// built: a pass over every sample is 0.1 s of a 512^3 scan.
  std::pair<float, float> valueRange() const { return valueRange_; }

 private:
  struct Kernel {
    int r = 1;
    std::vector<float> k0, k1, k2;  // index i + r
  };
  /// Which outputs computeBox writes: the value, + gradient, + Hessian.
  enum class Orders { kValue, kGradient, kHessian };
  struct Scratch;

  /// Computes the samples in box [lo, hi) into out: `stride` floats per sample (4: f, g; 10: f,
  /// g, H), rows of `pitch.x()` samples, slices of pitch.x() * pitch.y(). Reads past the grid
  /// clamp to its edge.
  void computeBox(const Vec3i& lo, const Vec3i& hi, Orders orders, float* out, int stride, const Vec3i& pitch,
                  Scratch& scratch) const;
  /// Brick b's samples, computing them on first use.
  const float* brickData(uint32_t b) const {
    const float* p = bricks_[b].load(std::memory_order_acquire);
    return p ? p : computeBrick(b);
  }
  const float* computeBrick(uint32_t b) const;
  /// 0 undecided, 1 with Hessian, 2 without.
  int hessianMode() const { return hessianMode_.load(std::memory_order_acquire); }
  void decideHessian(size_t newBricks) const;
  size_t brickFloats(bool hessian) const { return size_t(hessian ? 10 : 4) * kBrickSamples * kBrickSamples * kBrickSamples; }
  size_t tableBytes() const;
  void boundBricks();
  /// The stored floats of grid sample (i, j, k): f, gx, gy, gz (then the Hessian when stored).
  const float* sampleData(int i, int j, int k) const;
  /// Cell (c) and weights (t) of a world position, clamped to the grid.
  inline void locate(const Vec3f& p, int c[3], float t[3]) const;
  /// Brick and the offset (in samples) of cell c's lower corner in it.
  inline const float* cellData(const int c[3]) const;

  std::shared_ptr<const ScalarVolume> volume_;
  FieldOptions options_;
  Vec3i dims_{0, 0, 0};
  Vec3f origin_{0, 0, 0};
  Mat3f indexFromWorld_, worldFromIndex_;
  Mat3f worldFromIndexGradient_;  // index-space derivatives -> world: D S^-1
  Vec3d sigma_{1, 1, 1};
  Kernel kernels_[3];
  float voxel_ = 1;
  double cellVolume_ = 1;
  Vec3i brickDims_{0, 0, 0};
  std::vector<float> boundLo_, boundHi_;
  std::pair<float, float> valueRange_{0.f, 0.f};
  std::unique_ptr<std::atomic<const float*>[]> bricks_;
  std::unique_ptr<std::once_flag[]> brickOnce_;
  mutable LargeArena storage_;  // the computed bricks' samples, each written once under its brickOnce_
  mutable std::atomic<int> hessianMode_{0};
  mutable std::once_flag hessianOnce_;
  mutable std::atomic<size_t> brickBytesHeld_{0};
  mutable std::atomic<size_t> bricksComputed_{0};
};

inline void VolumeFields::locate(const Vec3f& p, int c[3], float t[3]) const {
  const Vec3f q = indexFromWorld_ * (p - origin_);
  for (int a = 0; a < 3; ++a) {
    const float hi = float(dims_[a] - 1);
    const float x = q[a] < 0 ? 0.f : (q[a] > hi ? hi : q[a]);
    int i = int(x);
    if (i > dims_[a] - 2) i = dims_[a] - 2;
    c[a] = i;
    t[a] = x - float(i);
  }
}

inline const float* VolumeFields::cellData(const int c[3]) const {
  const float* brick = brickData(brickOfCell(c[0], c[1], c[2]));
  const size_t stride = hasHessian() ? 10 : 4;
  const size_t local = (size_t(c[2] % kBrickCells) * kBrickSamples + size_t(c[1] % kBrickCells)) * kBrickSamples +
                       size_t(c[0] % kBrickCells);
  return brick + stride * local;
}

namespace fields_detail {

/// Trilinear interpolation of f, g (and H when h is given) from the cell whose lower corner's
/// floats start at c; `stride` floats per sample, `sy` and `sz` samples to the next row and slice.
inline void interpolate(const float* c, size_t stride, size_t sy, size_t sz, const float t[3], float& f, Vec3f& g,
                        float* h) {
  const size_t sx = stride;
  sy *= stride, sz *= stride;
  Vec4f acc = Vec4f::Zero();
  for (int k = 0; k < 2; ++k) {
    const float wz = k ? t[2] : 1 - t[2];
    for (int j = 0; j < 2; ++j) {
      const float wy = (j ? t[1] : 1 - t[1]) * wz;
      const float* row = c + k * sz + j * sy;
      acc += ((1 - t[0]) * wy) * Eigen::Map<const Vec4f>(row) + (t[0] * wy) * Eigen::Map<const Vec4f>(row + sx);
    }
  }
  f = acc[0];
  g = acc.tail<3>();
  if (!h) return;
  for (int q = 0; q < 6; ++q) h[q] = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const float w = (i ? t[0] : 1 - t[0]) * (j ? t[1] : 1 - t[1]) * (k ? t[2] : 1 - t[2]);
        const float* s = c + k * sz + j * sy + i * sx + 4;
        for (int q = 0; q < 6; ++q) h[q] += w * s[q];
      }
}

}  // namespace fields_detail

inline void VolumeFields::sample(const Vec3f& p, float& f, Vec3f& g) const {
  int c[3];
  float t[3];
  locate(p, c, t);
  const float* data = cellData(c);  // first: computing a brick may decide the layout
  fields_detail::interpolate(data, hasHessian() ? 10 : 4, kBrickSamples, size_t(kBrickSamples) * kBrickSamples, t,
                             f, g, nullptr);
}

inline void VolumeFields::sample(const Vec3f& p, float& f, Vec3f& g, float h[6]) const {
  int c[3];
  float t[3];
  locate(p, c, t);
  const float* data = cellData(c);
  if (!hasHessian()) {
    fields_detail::interpolate(data, 4, kBrickSamples, size_t(kBrickSamples) * kBrickSamples, t, f, g, nullptr);
    sampleHessian(p, h);
    return;
  }
  fields_detail::interpolate(data, 10, kBrickSamples, size_t(kBrickSamples) * kBrickSamples, t, f, g, h);
}

}  // namespace kinvis
