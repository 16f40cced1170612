#include "kinvis/volume/volume_fields.hpp"

#include <omp.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "kinvis/core/error.hpp"

namespace kinvis {
namespace {

constexpr int kChunk = 8;  // z slices per parallel work item

/// Sampled Gaussian derivative kernels of order 0, 1, 2 on taps -r..r, normalised so that they are
/// exact on polynomials up to degree 2 (correlation: out[x] = sum_i k[i] in[x + i]).
struct Kernels {
  int r = 1;
  std::vector<float> k0, k1, k2;  // index i + r
};

/// Taps each side of the kernels at sigma (voxels).
int kernelRadius(double sigma) { return std::max(1, int(std::ceil(3.0 * std::max(sigma, 0.5)))); }

Kernels makeKernels(double sigma) {
  Kernels k;
  sigma = std::max(sigma, 0.5);
  k.r = kernelRadius(sigma);
  const int n = 2 * k.r + 1;
  std::vector<double> e(n), g1(n), g2(n);
  double s0 = 0, s2 = 0;
  for (int i = -k.r; i <= k.r; ++i) {
    e[i + k.r] = std::exp(-0.5 * i * i / (sigma * sigma));
    s0 += e[i + k.r];
    s2 += double(i) * i * e[i + k.r];
  }
  const double c = s2 / s0;  // makes the second-derivative kernel sum to zero
  double m1 = 0, m2 = 0;
  for (int i = -k.r; i <= k.r; ++i) {
    g1[i + k.r] = i * e[i + k.r];
    g2[i + k.r] = (double(i) * i - c) * e[i + k.r];
    m1 += double(i) * g1[i + k.r];
    m2 += double(i) * i * g2[i + k.r];
  }
  for (int i = 0; i < n; ++i) {
    k.k0.push_back(float(e[i] / s0));
    k.k1.push_back(float(g1[i] / m1));
    k.k2.push_back(float(2.0 * g2[i] / m2));
  }
  return k;
}

size_t chunkBytes(const Vec3i& dims, int rz) {
  const size_t slice = size_t(dims.x()) * size_t(dims.y());
  const size_t m = size_t(kChunk + 2 * rz);
  return (6 * m + 3 + 10) * slice * sizeof(float) + size_t(dims.x() + 64) * sizeof(float);
}

}  // namespace

int fieldMarginSamples(double scale) {
  // sigma along the finest axis is `scale` voxels, coarser axes have fewer; label maps >= 1.
  return kernelRadius(std::max(scale, 1.0)) + 1;
}

size_t parseByteSize(const std::string& text, const std::string& parameter) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  std::string unit(end ? end : "");
  for (char& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (unit.size() >= 2 && unit.substr(unit.size() - 2) == "IB") unit.resize(unit.size() - 2);
  else if (!unit.empty() && unit.back() == 'B') unit.pop_back();
  double scale = 0;
  if (unit.empty()) scale = 1;
  else if (unit == "K") scale = 1024.0;
  else if (unit == "M") scale = 1024.0 * 1024;
  else if (unit == "G") scale = 1024.0 * 1024 * 1024;
  else if (unit == "T") scale = 1024.0 * 1024 * 1024 * 1024;
  if (end == text.c_str() || scale == 0 || !(v > 0) || !std::isfinite(v) || v * scale > 1.8e19)
    throw ParameterError(parameter, "", "expected a memory size such as 1.5G, 800M or 2147483648, got '" + text + "'");
  return size_t(v * scale);
}

size_t VolumeFields::bytesNeeded(size_t voxels, const Vec3i& dims, bool hessian) {
  // Worst case kernel radius for scale <= 1 is 3; the chunk buffers are small next to the fields.
  const size_t threads = size_t(std::max(1, omp_get_max_threads()));
  return voxels * (hessian ? 40 : 16) + threads * chunkBytes(dims, 3);
}

void checkFieldsFitBudget(const std::string& source, const Vec3i& dims, const FieldOptions& options) {
  const size_t voxels = size_t(dims.x()) * size_t(dims.y()) * size_t(dims.z());
  const size_t withoutH = VolumeFields::bytesNeeded(voxels, dims, false);
  const auto mib = [](size_t b) { return std::to_string((b + (1 << 20) - 1) >> 20) + " MiB"; };
  if (withoutH > options.maxMemoryBytes)
    throw ParameterError("max_memory", "",
                         "the derived fields of " + source + " (" + std::to_string(dims.x()) + "x" +
                         std::to_string(dims.y()) + "x" + std::to_string(dims.z()) + ") need at least " +
                         mib(withoutH) + ", more than the budget of " + mib(options.maxMemoryBytes));
}

VolumeFields::VolumeFields(const ScalarVolume& volume, const FieldOptions& options) {
  volume.validate();
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    throw ParameterError("scale", "", "expected a positive derivative scale (voxels)");
  dims_ = volume.dims;
  origin_ = volume.origin.cast<float>();
  const Mat3d w = volume.direction * volume.spacing.asDiagonal();
  worldFromIndex_ = w.cast<float>();
  indexFromWorld_ = w.inverse().cast<float>();
  voxel_ = float(volume.minSpacing());
  cellVolume_ = volume.spacing.prod();
  sigma_ = (options.scale * volume.minSpacing()) * volume.spacing.cwiseInverse();
  if (options.smoothLabelMaps && volume.looksLikeLabelMap()) sigma_ = sigma_.cwiseMax(1.0);

  checkFieldsFitBudget(volume.source, dims_, options);
  const size_t withH = bytesNeeded(volume.voxelCount(), dims_, true);
  precompute(volume, options.hessian && withH <= options.maxMemoryBytes);
}

void VolumeFields::precompute(const ScalarVolume& volume, bool storeHessian) {
  const int nx = dims_.x(), ny = dims_.y(), nz = dims_.z();
  const size_t slice = size_t(nx) * size_t(ny), voxels = volume.voxelCount();
  const Kernels kx = makeKernels(sigma_.x()), ky = makeKernels(sigma_.y()), kz = makeKernels(sigma_.z());
  fg_.assign(4 * voxels, 0.f);
  if (storeHessian) hess_.assign(6 * voxels, 0.f);
  // Index derivatives -> world: grad_w = M grad_i, H_w = M H_i M^T with M = D S^-1.
  const Mat3f M = (volume.direction * volume.spacing.cwiseInverse().asDiagonal()).cast<float>();
  const float* src = volume.values.data();
  const int chunks = (nz + kChunk - 1) / kChunk;

#pragma omp parallel
  {
    const int m = kChunk + 2 * kz.r;
    std::vector<float> bufs(6 * size_t(m) * slice), ax(3 * slice), row(size_t(nx + 2 * kx.r));
    std::vector<float> acc(10 * slice);
#pragma omp for schedule(dynamic, 1)
    for (int chunk = 0; chunk < chunks; ++chunk) {
      const int z0 = chunk * kChunk, z1 = std::min(nz, z0 + kChunk);
      const int zlo = z0 - kz.r, zhi = z1 + kz.r;
      // xy passes of every slice the chunk's z taps read.
      for (int zz = zlo; zz < zhi; ++zz) {
        const float* s = src + size_t(std::clamp(zz, 0, nz - 1)) * slice;
        for (int y = 0; y < ny; ++y) {
          for (int x = -kx.r; x < nx + kx.r; ++x) row[x + kx.r] = s[size_t(y) * nx + std::clamp(x, 0, nx - 1)];
          float* a0 = &ax[size_t(y) * nx];
          float* a1 = a0 + slice;
          float* a2 = a1 + slice;
          for (int x = 0; x < nx; ++x) {
            float v0 = 0, v1 = 0, v2 = 0;
            for (int i = 0; i <= 2 * kx.r; ++i) {
              const float v = row[x + i];
              v0 += kx.k0[i] * v, v1 += kx.k1[i] * v, v2 += kx.k2[i] * v;
            }
            a0[x] = v0, a1[x] = v1, a2[x] = v2;
          }
        }
        // b00, b01, b02 from a0; b10, b11 from a1; b20 from a2 (first index x order, second y).
        float* b[6];
        for (int c = 0; c < 6; ++c) b[c] = &bufs[(size_t(c) * m + size_t(zz - zlo)) * slice];
        std::fill(b[0], b[0] + slice, 0.f);
        for (int c = 1; c < 6; ++c) std::fill(b[c], b[c] + slice, 0.f);
        for (int y = 0; y < ny; ++y) {
          for (int j = 0; j <= 2 * ky.r; ++j) {
            const size_t off = size_t(std::clamp(y + j - ky.r, 0, ny - 1)) * nx;
            const float w0 = ky.k0[j], w1 = ky.k1[j], w2 = ky.k2[j];
            const float *a0 = &ax[off], *a1 = a0 + slice, *a2 = a1 + slice;
            float *o00 = b[0] + size_t(y) * nx, *o01 = b[1] + size_t(y) * nx, *o02 = b[2] + size_t(y) * nx;
            float *o10 = b[3] + size_t(y) * nx, *o11 = b[4] + size_t(y) * nx, *o20 = b[5] + size_t(y) * nx;
            for (int x = 0; x < nx; ++x) {
              o00[x] += w0 * a0[x], o01[x] += w1 * a0[x], o02[x] += w2 * a0[x];
              o10[x] += w0 * a1[x], o11[x] += w1 * a1[x], o20[x] += w0 * a2[x];
            }
          }
        }
      }
      // z pass and conversion to the world frame.
      for (int z = z0; z < z1; ++z) {
        std::fill(acc.begin(), acc.end(), 0.f);
        float* A[10];
        for (int c = 0; c < 10; ++c) A[c] = &acc[size_t(c) * slice];
        for (int t = 0; t <= 2 * kz.r; ++t) {
          const size_t zl = size_t(z + t - kz.r - zlo);
          const float w0 = kz.k0[t], w1 = kz.k1[t], w2 = kz.k2[t];
          const float* b00 = &bufs[(0 * size_t(m) + zl) * slice];
          const float* b01 = &bufs[(1 * size_t(m) + zl) * slice];
          const float* b02 = &bufs[(2 * size_t(m) + zl) * slice];
          const float* b10 = &bufs[(3 * size_t(m) + zl) * slice];
          const float* b11 = &bufs[(4 * size_t(m) + zl) * slice];
          const float* b20 = &bufs[(5 * size_t(m) + zl) * slice];
          // A: f, fx, fy, fz, fxx, fxy, fxz, fyy, fyz, fzz (index units)
          for (size_t n = 0; n < slice; ++n) {
            A[0][n] += w0 * b00[n], A[3][n] += w1 * b00[n], A[9][n] += w2 * b00[n];
            A[2][n] += w0 * b01[n], A[8][n] += w1 * b01[n], A[7][n] += w0 * b02[n];
            A[1][n] += w0 * b10[n], A[6][n] += w1 * b10[n], A[5][n] += w0 * b11[n];
            A[4][n] += w0 * b20[n];
          }
        }
        float* out = &fg_[4 * size_t(z) * slice];
        float* hout = storeHessian ? &hess_[6 * size_t(z) * slice] : nullptr;
        for (size_t n = 0; n < slice; ++n) {
          const Vec3f gi(A[1][n], A[2][n], A[3][n]);
          const Vec3f gw = M * gi;
          out[4 * n] = A[0][n];
          out[4 * n + 1] = gw.x(), out[4 * n + 2] = gw.y(), out[4 * n + 3] = gw.z();
          if (hout) {
            Mat3f Hi;
            Hi << A[4][n], A[5][n], A[6][n], A[5][n], A[7][n], A[8][n], A[6][n], A[8][n], A[9][n];
            const Mat3f Hw = M * Hi * M.transpose();
            float* h = hout + 6 * n;
            h[0] = Hw(0, 0), h[1] = Hw(0, 1), h[2] = Hw(0, 2), h[3] = Hw(1, 1), h[4] = Hw(1, 2), h[5] = Hw(2, 2);
          }
        }
      }
    }
  }
}

void VolumeFields::sampleHessian(const Vec3f& p, float h[6]) const {
  if (!hess_.empty()) {
    float t[3];
    interpolateHessian(locate(p, t), t, h);
    return;
  }
  // Central differences of the interpolated gradient, half a voxel along each world axis.
  const float d = 0.5f * voxel_;
  Mat3f H;
  for (int a = 0; a < 3; ++a) {
    Vec3f e = Vec3f::Zero();
    e[a] = d;
    float f0, f1;
    Vec3f g0, g1;
    sample(p - e, f0, g0);
    sample(p + e, f1, g1);
    H.col(a) = (g1 - g0) / (2 * d);
  }
  H = 0.5f * (H + H.transpose()).eval();
  h[0] = H(0, 0), h[1] = H(0, 1), h[2] = H(0, 2), h[3] = H(1, 1), h[4] = H(1, 2), h[5] = H(2, 2);
}

}  // namespace kinvis
