#pragma once
// Smooth reconstruction of a scalar volume and its derivatives (issue 4 "Fields and curvature"):
// the value, gradient and Hessian are precomputed on the grid with separable Gaussian derivative
// kernels (sigma = scale x the smallest spacing, in world units, so anisotropic grids smooth the
// same world-space amount) and sampled trilinearly. Gradient and Hessian are stored in the world
// frame (1/world units, 1/world units^2), so callers never see index space.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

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

/// Throws ParameterError("max_memory", ...) when even value + gradient of the fields of a volume of
/// `dims` samples would not fit options.maxMemoryBytes: what VolumeFields checks first, callable
/// with a header's dims before any sample is read. source names the volume in the message.
void checkFieldsFitBudget(const std::string& source, const Vec3i& dims, const FieldOptions& options);

/// Grid samples beyond a region that the fields inside it read, along each axis: the derivative
/// kernels' radius at `scale` (label maps at least 1), plus one for a Hessian differenced from the
/// gradient. A piece of a volume with this many ghost layers has the whole volume's fields inside.
int fieldMarginSamples(double scale);

/// Precomputed value + gradient (+ Hessian) of a volume, sampled at world positions.
class VolumeFields {
 public:
  /// Precomputes the fields; throws ParameterError("max_memory", ...) when even value + gradient
  /// (16 bytes per voxel) would not fit the budget, or when the volume is invalid.
  VolumeFields(const ScalarVolume& volume, const FieldOptions& options);

  /// Bytes the precomputation needs for a volume of `voxels` samples (with or without Hessian).
  static size_t bytesNeeded(size_t voxels, const Vec3i& dims, bool hessian);

  /// Smoothed value f and world gradient g at world position p (clamped to the grid).
  inline void sample(const Vec3f& p, float& f, Vec3f& g) const;
  /// Hessian at p, world frame, as xx, xy, xz, yy, yz, zz (1/world units^2). Interpolated from the
  /// stored Hessian, or central differences of the gradient when the budget left it out.
  void sampleHessian(const Vec3f& p, float h[6]) const;
  /// Value, gradient and Hessian at p: the same values as the two samples above, with the cell
  /// located once.
  inline void sample(const Vec3f& p, float& f, Vec3f& g, float h[6]) const;
  /// Value, gradient and Hessian of grid sample (i, j, k).
  float valueAt(int i, int j, int k) const { return fg_[4 * linear(i, j, k)]; }
  /// World gradient at grid sample (i, j, k).
  Vec3f gradientAt(int i, int j, int k) const {
    const float* c = &fg_[4 * linear(i, j, k) + 1];
    return {c[0], c[1], c[2]};
  }

  /// Fractional index of a world position.
  Vec3f indexFromWorld(const Vec3f& p) const { return indexFromWorld_ * (p - origin_); }
  /// World position of a fractional index.
  Vec3f worldFromIndex(const Vec3f& q) const { return origin_ + worldFromIndex_ * q; }
  /// Samples along each axis.
  const Vec3i& dims() const { return dims_; }
  /// Smallest spacing, world units (the voxel size used for tolerances).
  float voxel() const { return voxel_; }
  /// Product of the spacings: the world volume of one cell.
  double cellVolume() const { return cellVolume_; }
  /// True when the Hessian is stored (else it is differenced from the gradient).
  bool hasHessian() const { return !hess_.empty(); }
  /// Bytes held by the fields.
  size_t bytes() const { return (fg_.capacity() + hess_.capacity()) * sizeof(float); }
  /// Gaussian sigma per index axis, voxels.
  const Vec3d& sigmaVoxels() const { return sigma_; }

 private:
  size_t linear(int i, int j, int k) const {
    return (size_t(k) * size_t(dims_.y()) + size_t(j)) * size_t(dims_.x()) + size_t(i);
  }
  void precompute(const ScalarVolume& volume, bool storeHessian);
  /// Cell corner (i0, j0, k0) and weights (tx, ty, tz) of a world position.
  inline size_t locate(const Vec3f& p, float t[3]) const;
  /// Trilinear interpolation of value and gradient in the cell at `base` with weights t.
  inline void interpolateValueGradient(size_t base, const float t[3], float& f, Vec3f& g) const;
  /// Trilinear interpolation of the stored Hessian in the cell at `base` with weights t.
  inline void interpolateHessian(size_t base, const float t[3], float h[6]) const;

  Vec3i dims_{0, 0, 0};
  Vec3f origin_{0, 0, 0};
  Mat3f indexFromWorld_, worldFromIndex_;
  Vec3d sigma_{1, 1, 1};
  float voxel_ = 1;
  double cellVolume_ = 1;
  std::vector<float> fg_;    // f, gx, gy, gz per voxel (world frame)
  std::vector<float> hess_;  // xx, xy, xz, yy, yz, zz per voxel (world frame), may be empty
};

inline size_t VolumeFields::locate(const Vec3f& p, float t[3]) const {
  const Vec3f q = indexFromWorld_ * (p - origin_);
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const float hi = float(dims_[a] - 1);
    const float x = q[a] < 0 ? 0.f : (q[a] > hi ? hi : q[a]);
    int i = int(x);
    if (i > dims_[a] - 2) i = dims_[a] - 2;
    c[a] = i;
    t[a] = x - float(i);
  }
  return linear(c[0], c[1], c[2]);
}

inline void VolumeFields::interpolateValueGradient(size_t base, const float t[3], float& f, Vec3f& g) const {
  const size_t sx = 4, sy = 4 * size_t(dims_.x()), sz = sy * size_t(dims_.y());
  const float* c = fg_.data() + 4 * base;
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
}

inline void VolumeFields::sample(const Vec3f& p, float& f, Vec3f& g) const {
  float t[3];
  interpolateValueGradient(locate(p, t), t, f, g);
}

inline void VolumeFields::interpolateHessian(size_t base, const float t[3], float h[6]) const {
  const size_t sy = size_t(dims_.x()), sz = sy * size_t(dims_.y());
  for (int c = 0; c < 6; ++c) h[c] = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const float w = (i ? t[0] : 1 - t[0]) * (j ? t[1] : 1 - t[1]) * (k ? t[2] : 1 - t[2]);
        const float* c = &hess_[6 * (base + k * sz + j * sy + i)];
        for (int q = 0; q < 6; ++q) h[q] += w * c[q];
      }
}

inline void VolumeFields::sample(const Vec3f& p, float& f, Vec3f& g, float h[6]) const {
  if (hess_.empty()) {
    sample(p, f, g);
    sampleHessian(p, h);
    return;
  }
  float t[3];
  const size_t base = locate(p, t);
  interpolateValueGradient(base, t, f, g);
  interpolateHessian(base, t, h);
}

}  // namespace kinvis
