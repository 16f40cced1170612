#include "kinvis/volume/volume_fields.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "kinvis/core/error.hpp"

namespace kinvis {
namespace {

constexpr int kB = VolumeFields::kBrickCells;
constexpr int kS = VolumeFields::kBrickSamples;

/// out[n] += w * in[n]: the kernels' one step, on distinct arrays (so it is vectorised).
inline void addScaled(float* __restrict out, float w, const float* __restrict in, size_t n) {
  for (size_t q = 0; q < n; ++q) out[q] += w * in[q];
}

/// Taps each side of the kernels at sigma (voxels).
int kernelRadius(double sigma) { return std::max(1, int(std::ceil(3.0 * std::max(sigma, 0.5)))); }

std::string mib(size_t b) { return std::to_string((b + (1 << 20) - 1) >> 20) + " MiB"; }

std::string dimsText(const Vec3i& d) {
  return std::to_string(d.x()) + "x" + std::to_string(d.y()) + "x" + std::to_string(d.z());
}

/// Bricks along an axis of n samples (n - 1 cells).
int bricksAlong(int n) { return std::max(1, (n - 1 + kB - 1) / kB); }

}  // namespace

/// Per-thread buffers of computeBox.
struct VolumeFields::Scratch {
  std::vector<float> row, ax, bufs, acc;
};

std::pair<float, float> valueRangeOf(const ScalarVolume& volume, const VolumeFields* fields) {
  return fields && &fields->volume() == &volume ? fields->valueRange() : volume.valueRange();
}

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
  // Every brick of the grid, with its one sample of overlap, and the tables.
  const size_t bricks = size_t(bricksAlong(dims.x())) * size_t(bricksAlong(dims.y())) * size_t(bricksAlong(dims.z()));
  const size_t perBrick = size_t(hessian ? 10 : 4) * kS * kS * kS * sizeof(float);
  (void)voxels;
  return bricks * perBrick + bricks * 32;
}

void checkVolumeFitsMemory(const std::string& source, const Vec3i& dims) {
  const size_t voxels = size_t(dims.x()) * size_t(dims.y()) * size_t(dims.z());
  const size_t bricks = size_t(bricksAlong(dims.x())) * size_t(bricksAlong(dims.y())) * size_t(bricksAlong(dims.z()));
  const size_t need = voxels * sizeof(float) + bricks * 32;
  // What this process may have: the machine's memory, or less under an address-space limit.
  size_t limit = std::numeric_limits<size_t>::max();
  const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && pageSize > 0) limit = size_t(pages) * size_t(pageSize);
  struct rlimit space {};
  if (getrlimit(RLIMIT_AS, &space) == 0 && space.rlim_cur != RLIM_INFINITY) limit = std::min(limit, size_t(space.rlim_cur));
  if (need > limit)
    throw InputError(source, "", "its " + dimsText(dims) + " samples need " + mib(need) +
                                     " as floats, more than the " + mib(limit) +
                                     " of memory this process may have (the machine's, or ulimit -v)");
}

VolumeFields::VolumeFields(const ScalarVolume& volume, const FieldOptions& options)
    : VolumeFields(std::make_shared<const ScalarVolume>(volume), options) {}

VolumeFields::VolumeFields(std::shared_ptr<const ScalarVolume> shared, const FieldOptions& options)
    : volume_(std::move(shared)), options_(options) {
  KINVIS_CHECK(volume_ != nullptr, "fields need a volume");
  const ScalarVolume& volume = *volume_;
  volume.validate();
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    throw ParameterError("scale", "", "expected a positive derivative scale (voxels)");
  dims_ = volume.dims;
  origin_ = volume.origin.cast<float>();
  const Mat3d w = volume.direction * volume.spacing.asDiagonal();
  worldFromIndex_ = w.cast<float>();
  indexFromWorld_ = w.inverse().cast<float>();
  // Index derivatives -> world: grad_w = M grad_i, H_w = M H_i M^T with M = D S^-1.
  worldFromIndexGradient_ = (volume.direction * volume.spacing.cwiseInverse().asDiagonal()).cast<float>();
  voxel_ = float(volume.minSpacing());
  cellVolume_ = volume.spacing.prod();
  sigma_ = (options.scale * volume.minSpacing()) * volume.spacing.cwiseInverse();
  if (options.smoothLabelMaps && volume.looksLikeLabelMap()) sigma_ = sigma_.cwiseMax(1.0);

  // Sampled Gaussian derivative kernels of order 0, 1, 2 on taps -r..r, normalised so that they
  // are exact on polynomials up to degree 2 (correlation: out[x] = sum_i k[i] in[x + i]).
  for (int a = 0; a < 3; ++a) {
    Kernel& k = kernels_[a];
    const double sigma = std::max(sigma_[a], 0.5);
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
  }

  for (int a = 0; a < 3; ++a) brickDims_[a] = bricksAlong(dims_[a]);
  const size_t bricks = size_t(brickDims_.prod());
  bricks_.reset(new std::atomic<const float*>[bricks]);
  for (size_t b = 0; b < bricks; ++b) bricks_[b].store(nullptr, std::memory_order_relaxed);
  brickOnce_.reset(new std::once_flag[bricks]);
  boundBricks();
}

size_t VolumeFields::tableBytes() const {
  const size_t bricks = size_t(brickDims_.prod());
  return bricks * (sizeof(std::atomic<const float*>) + sizeof(std::once_flag) +
                   2 * sizeof(float));
}

void VolumeFields::boundBricks() {
  // The smoothing kernel is non-negative and sums to one, so a smoothed value, and every trilinear
  // blend of them, lies between the smallest and largest sample within the kernel's reach: the
  // brick's samples widened by the radius along each axis. Separable: rows, then columns, then
  // slices of bricks.
  const ScalarVolume& v = *volume_;
  const int nx = dims_.x(), ny = dims_.y(), nz = dims_.z();
  const int bx = brickDims_.x(), by = brickDims_.y(), bz = brickDims_.z();
  const int rx = kernels_[0].r, ry = kernels_[1].r, rz = kernels_[2].r;
  const auto span = [](int brick, int r, int n) {
    return std::make_pair(std::max(0, brick * kB - r), std::min(n - 1, brick * kB + kB + r));
  };
  // x: per (y, z) row and brick column.
  std::vector<float> lo1(size_t(bx) * ny * nz), hi1(lo1.size());
#pragma omp parallel for schedule(static)
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y) {
      const float* row = &v.values[v.linear(0, y, z)];
      for (int b = 0; b < bx; ++b) {
        const auto [a, e] = span(b, rx, nx);
        float lo = row[a], hi = row[a];
        for (int x = a + 1; x <= e; ++x) lo = std::min(lo, row[x]), hi = std::max(hi, row[x]);
        const size_t o = (size_t(z) * ny + y) * bx + b;
        lo1[o] = lo, hi1[o] = hi;
      }
    }
  // y: per z slice, brick column and brick row.
  std::vector<float> lo2(size_t(bx) * by * nz), hi2(lo2.size());
#pragma omp parallel for schedule(static)
  for (int z = 0; z < nz; ++z)
    for (int bj = 0; bj < by; ++bj) {
      const auto [a, e] = span(bj, ry, ny);
      for (int bi = 0; bi < bx; ++bi) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int y = a; y <= e; ++y) {
          const size_t o = (size_t(z) * ny + y) * bx + bi;
          lo = std::min(lo, lo1[o]), hi = std::max(hi, hi1[o]);
        }
        const size_t o = (size_t(z) * by + bj) * bx + bi;
        lo2[o] = lo, hi2[o] = hi;
      }
    }
  // z, and a margin for rounding in the sums.
  valueRange_ = v.valueRange();
  const auto [vlo, vhi] = valueRange_;
  const float slack = 1e-5f * std::max({std::fabs(vlo), std::fabs(vhi), vhi - vlo, 1e-30f});
  boundLo_.assign(size_t(bx) * by * bz, 0.f);
  boundHi_.assign(boundLo_.size(), 0.f);
#pragma omp parallel for schedule(static)
  for (int bk = 0; bk < bz; ++bk) {
    const auto [a, e] = span(bk, rz, nz);
    for (int bj = 0; bj < by; ++bj)
      for (int bi = 0; bi < bx; ++bi) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int z = a; z <= e; ++z) {
          const size_t o = (size_t(z) * by + bj) * bx + bi;
          lo = std::min(lo, lo2[o]), hi = std::max(hi, hi2[o]);
        }
        const uint32_t b = brickIndex(bi, bj, bk);
        boundLo_[b] = lo - slack, boundHi_[b] = hi + slack;
      }
  }
}

void VolumeFields::computeBox(const Vec3i& lo, const Vec3i& hi, Orders orders, float* out, int stride,
                              const Vec3i& pitch, Scratch& s) const {
  const ScalarVolume& v = *volume_;
  const int nx = dims_.x(), ny = dims_.y(), nz = dims_.z();
  const Kernel &kx = kernels_[0], &ky = kernels_[1], &kz = kernels_[2];
  const int bx = hi.x() - lo.x(), by = hi.y() - lo.y(), bz = hi.z() - lo.z();
  const int ey = by + 2 * ky.r, ez = bz + 2 * kz.r;  // rows and slices the box's taps read
  const bool gradient = orders != Orders::kValue, hessian = orders == Orders::kHessian;
  const size_t plane = size_t(bx) * by;
  // bufs: b00, b01, b02, b10, b11, b20 (first index the x order, second the y order) per slice.
  const int nbuf = hessian ? 6 : gradient ? 3 : 1;
  s.row.resize(size_t(bx + 2 * kx.r));
  s.ax.resize(3 * size_t(bx) * ey);
  s.bufs.resize(size_t(nbuf) * ez * plane);
  s.acc.resize(10 * plane);
  const size_t axPlane = size_t(bx) * ey;
  float* const a0s = s.ax.data();
  float* const a1s = a0s + axPlane;
  float* const a2s = a1s + axPlane;
  const auto buf = [&](int c, int slice) { return &s.bufs[(size_t(c) * ez + size_t(slice)) * plane]; };
  // Buffer numbers: b00, b01, b02, b10, b11, b20; for the gradient alone b00, b01, b10.
  const int i00 = 0, i01 = 1, i02 = 2, i10 = hessian ? 3 : 2, i11 = 4, i20 = 5;

  for (int zs = 0; zs < ez; ++zs) {
    const int zz = std::clamp(lo.z() - kz.r + zs, 0, nz - 1);
    // x pass of every row the y taps read.
    for (int ys = 0; ys < ey; ++ys) {
      const float* src = &v.values[v.linear(0, std::clamp(lo.y() - ky.r + ys, 0, ny - 1), zz)];
      // Row entry x is grid sample x0 + x, clamped to the grid: [a, e) lies inside it.
      const int x0 = lo.x() - kx.r, xn = bx + 2 * kx.r;
      const int a = std::clamp(-x0, 0, xn), e = std::clamp(nx - x0, a, xn);
      float* row = s.row.data();
      std::fill(row, row + a, src[0]);
      std::copy(src + x0 + a, src + x0 + e, row + a);
      std::fill(row + e, row + xn, src[nx - 1]);
      // Tap by tap over the whole row (vectorised across x): each output still sums its taps
      // from the first to the last, from zero, so every path gets the same value bit for bit.
      float* a0 = a0s + size_t(ys) * bx;
      float* a1 = a1s + size_t(ys) * bx;
      float* a2 = a2s + size_t(ys) * bx;
      std::fill(a0, a0 + bx, 0.f);
      if (gradient) std::fill(a1, a1 + bx, 0.f);
      if (hessian) std::fill(a2, a2 + bx, 0.f);
      for (int i = 0; i <= 2 * kx.r; ++i) {
        const float* in = s.row.data() + i;
        const float w0 = kx.k0[i], w1 = kx.k1[i], w2 = kx.k2[i];
        addScaled(a0, w0, in, size_t(bx));
        if (gradient) addScaled(a1, w1, in, size_t(bx));
        if (hessian) addScaled(a2, w2, in, size_t(bx));
      }
    }
    // y pass.
    float* o[6] = {};
    o[i00] = buf(i00, zs);
    if (gradient) o[i01] = buf(i01, zs), o[i10] = buf(i10, zs);
    if (hessian) o[i02] = buf(i02, zs), o[i11] = buf(i11, zs), o[i20] = buf(i20, zs);
    for (int c = 0; c < nbuf; ++c) std::fill(buf(c, zs), buf(c, zs) + plane, 0.f);
    for (int y = 0; y < by; ++y) {
      for (int j = 0; j <= 2 * ky.r; ++j) {
        const size_t off = size_t(y + j) * bx;
        const float w0 = ky.k0[j], w1 = ky.k1[j], w2 = ky.k2[j];
        const float *a0 = a0s + off, *a1 = a1s + off, *a2 = a2s + off;
        const size_t row = size_t(y) * bx;
        // One output per loop, so that each loop is vectorised (the same sums in the same order).
        addScaled(o[i00] + row, w0, a0, size_t(bx));
        if (gradient) addScaled(o[i01] + row, w1, a0, size_t(bx)), addScaled(o[i10] + row, w0, a1, size_t(bx));
        if (hessian) {
          addScaled(o[i02] + row, w2, a0, size_t(bx));
          addScaled(o[i11] + row, w1, a1, size_t(bx));
          addScaled(o[i20] + row, w0, a2, size_t(bx));
        }
      }
    }
  }
  // z pass and conversion to the world frame.
  const Mat3f& M = worldFromIndexGradient_;
  float* A[10];
  const size_t nacc = hessian ? 10 : gradient ? 4 : 1;  // the accumulators in use
  for (int c = 0; c < 10; ++c) A[c] = &s.acc[size_t(c) * plane];
  for (int z = 0; z < bz; ++z) {
    std::fill(s.acc.begin(), s.acc.begin() + ptrdiff_t(nacc * plane), 0.f);
    for (int t = 0; t <= 2 * kz.r; ++t) {
      const int zl = z + t;
      const float w0 = kz.k0[t], w1 = kz.k1[t], w2 = kz.k2[t];
      // A: f, fx, fy, fz, fxx, fxy, fxz, fyy, fyz, fzz (index units)
      const float* b00 = buf(i00, zl);
      addScaled(A[0], w0, b00, plane);
      if (gradient) {
        addScaled(A[3], w1, b00, plane);
        addScaled(A[2], w0, buf(i01, zl), plane);
        addScaled(A[1], w0, buf(i10, zl), plane);
      }
      if (hessian) {
        addScaled(A[9], w2, b00, plane);
        addScaled(A[8], w1, buf(i01, zl), plane);
        addScaled(A[7], w0, buf(i02, zl), plane);
        addScaled(A[6], w1, buf(i10, zl), plane);
        addScaled(A[5], w0, buf(i11, zl), plane);
        addScaled(A[4], w0, buf(i20, zl), plane);
      }
    }
    for (int y = 0; y < by; ++y)
      for (int x = 0; x < bx; ++x) {
        const size_t n = size_t(y) * bx + x;
        float* d = out + size_t(stride) * ((size_t(z) * pitch.y() + y) * pitch.x() + x);
        d[0] = A[0][n];
        if (!gradient) continue;
        const Vec3f gw = M * Vec3f(A[1][n], A[2][n], A[3][n]);
        d[1] = gw.x(), d[2] = gw.y(), d[3] = gw.z();
        if (!hessian) continue;
        Mat3f Hi;
        Hi << A[4][n], A[5][n], A[6][n], A[5][n], A[7][n], A[8][n], A[6][n], A[8][n], A[9][n];
        const Mat3f Hw = M * Hi * M.transpose();
        float* h = d + 4;
        h[0] = Hw(0, 0), h[1] = Hw(0, 1), h[2] = Hw(0, 2), h[3] = Hw(1, 1), h[4] = Hw(1, 2), h[5] = Hw(2, 2);
      }
  }
}

void VolumeFields::decideHessian(size_t newBricks) const {
  std::call_once(hessianOnce_, [&] {
    const size_t withH = brickBytesHeld_.load() + bytesFor(newBricks, true);
    hessianMode_.store(options_.hessian && withH <= options_.maxMemoryBytes ? 1 : 2, std::memory_order_release);
  });
}

const float* VolumeFields::computeBrick(uint32_t b) const {
  decideHessian(1);
  std::call_once(brickOnce_[b], [&] {
    const bool hessian = hasHessian();
    const Vec3i lo = brickCoords(b) * kB;
    const Vec3i hi = (lo + Vec3i::Constant(kS)).cwiseMin(dims_);
    const size_t floats = brickFloats(hessian);
    auto* data = static_cast<float*>(storage_.allocate(floats * sizeof(float)));
    thread_local Scratch scratch;
    computeBox(lo, hi, hessian ? Orders::kHessian : Orders::kGradient, data, hessian ? 10 : 4,
               Vec3i::Constant(kS), scratch);
    brickBytesHeld_ += floats * sizeof(float);
    ++bricksComputed_;
    bricks_[b].store(data, std::memory_order_release);
  });
  return bricks_[b].load(std::memory_order_acquire);
}

std::vector<uint32_t> VolumeFields::bricksMeeting(double lo, double hi) const {
  std::vector<uint32_t> out;
  for (uint32_t b = 0; b < uint32_t(boundLo_.size()); ++b)
    if (double(boundHi_[b]) >= lo && double(boundLo_[b]) <= hi) out.push_back(b);
  return out;
}

void VolumeFields::prepare(const std::vector<uint32_t>& bricks) const {
  std::vector<uint32_t> todo;
  for (uint32_t b : bricks)
    if (!brickComputed(b)) todo.push_back(b);
  std::sort(todo.begin(), todo.end());
  todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
  decideHessian(todo.size());
  const size_t need = brickBytesHeld_.load() + bytesFor(todo.size(), hasHessian());
  if (need > options_.maxMemoryBytes)
    throw ParameterError("max_memory", "",
                         "the derived fields of " + volume_->source + " (" + dimsText(dims_) +
                             ") near the chosen level sets need " + mib(need) + " (" +
                             std::to_string(bricksComputed_.load() + todo.size()) + " of " +
                             std::to_string(boundLo_.size()) + " bricks), more than the budget of " +
                             mib(options_.maxMemoryBytes));
#pragma omp parallel for schedule(dynamic, 4)
  for (size_t n = 0; n < todo.size(); ++n) computeBrick(todo[n]);
}

const float* VolumeFields::sampleData(int i, int j, int k) const {
  const Vec3i brick = brickOfSample(i, j, k);
  const Vec3i local = Vec3i(i, j, k) - brick * kB;
  const float* data = brickData(brickIndex(brick.x(), brick.y(), brick.z()));
  const size_t stride = hasHessian() ? 10 : 4;
  return data + stride * ((size_t(local.z()) * kS + size_t(local.y())) * kS + size_t(local.x()));
}

float VolumeFields::peekValue(int i, int j, int k) const {
  const Vec3i brick = brickOfSample(i, j, k);
  if (brickComputed(brickIndex(brick.x(), brick.y(), brick.z()))) return valueAt(i, j, k);
  thread_local Scratch scratch;
  float f = 0;
  computeBox(Vec3i(i, j, k), Vec3i(i + 1, j + 1, k + 1), Orders::kValue, &f, 1, Vec3i::Ones(), scratch);
  return f;
}

void VolumeFields::peekSample(const Vec3f& p, float& f, Vec3f& g, float h[6]) const {
  int c[3];
  float t[3];
  locate(p, c, t);
  if (brickComputed(brickOfCell(c[0], c[1], c[2]))) return sample(p, f, g, h);
  // The Hessian from the kernels, also where the budget leaves it out of the bricks.
  thread_local Scratch scratch;
  float corners[8 * 10];
  computeBox(Vec3i(c[0], c[1], c[2]), Vec3i(c[0] + 2, c[1] + 2, c[2] + 2), Orders::kHessian, corners, 10,
             Vec3i(2, 2, 2), scratch);
  fields_detail::interpolate(corners, 10, 2, 4, t, f, g, h);
}

void VolumeFields::sweep(int zFrom, int zTo,
                         const std::function<void(const Vec3i& lo, const Vec3i& hi, const float* fg)>& box) const {
  constexpr int kRows = 32, kSlices = kSweepSlices;
  zFrom = std::max(zFrom, 0), zTo = std::min(zTo, dims_.z());
  const int ry = (dims_.y() + kRows - 1) / kRows, rz = (std::max(zTo - zFrom, 0) + kSlices - 1) / kSlices;
#pragma omp parallel
  {
    Scratch scratch;
    std::vector<float> out;
#pragma omp for schedule(dynamic, 1) collapse(2)
    for (int zb = 0; zb < rz; ++zb)
      for (int yb = 0; yb < ry; ++yb) {
        const Vec3i lo(0, yb * kRows, zFrom + zb * kSlices);
        const Vec3i hi(dims_.x(), std::min(dims_.y(), lo.y() + kRows), std::min(zTo, lo.z() + kSlices));
        const Vec3i size = hi - lo;
        out.resize(4 * size_t(size.prod()));
        computeBox(lo, hi, Orders::kGradient, out.data(), 4, size, scratch);
        box(lo, hi, out.data());
      }
  }
}

void VolumeFields::sampleHessian(const Vec3f& p, float h[6]) const {
  if (hessianMode() == 0) decideHessian(0);
  if (hasHessian()) {
    int c[3];
    float t[3];
    locate(p, c, t);
    const float* data = cellData(c);
    float f;
    Vec3f g;
    fields_detail::interpolate(data, 10, kS, size_t(kS) * kS, t, f, g, h);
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
