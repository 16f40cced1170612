#include "kinvis/volume/level_set_tf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {
namespace {

double median(std::vector<float>& values) {
  if (values.empty()) return 0;
  auto mid = values.begin() + values.size() / 2;
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// One shell: a triangle of opacity around a representative isovalue.
struct Shell {
  double iso, halfWidth;
  Vec3f color;
};

int latticeStride(const Vec3i& d);

// How many grid samples of the reconstructed field lie in a value range (a fine histogram of a
// lattice of samples). Only bricks whose value bound meets a range are read, each once: the
// others hold no sample in it. Bricks not computed yet are evaluated sample by sample on a sparse
// lattice (nothing kept), computed and kept on the full one.
class ValueCounts {
 public:
  ValueCounts(const VolumeFields& fields, double lo, double hi)
      : fields_(fields), lo_(lo), width_((hi > lo ? hi - lo : 1.0) / kBins), stride_(latticeStride(fields.dims())),
        lattice_(size_t(fields.brickDims().prod())), read_(lattice_.size(), 0) {}
  /// Samples with a value in [a, b] (whole bins).
  double count(double a, double b) const {
    const int ba = bin(a), bb = bin(b);
    // The bins' value range, a bin wider each side against rounding.
    const double from = ba <= 1 ? -std::numeric_limits<double>::infinity() : lo_ + (ba - 1) * width_;
    const double to = bb >= kBins - 2 ? std::numeric_limits<double>::infinity() : lo_ + (bb + 2) * width_;
    const std::vector<uint32_t> bricks = fields_.bricksMeeting(from, to);
    std::vector<uint32_t> unread;
    for (uint32_t b : bricks)
      if (!read_[b]) unread.push_back(b);
#pragma omp parallel for schedule(dynamic, 4)
    for (size_t n = 0; n < unread.size(); ++n) readBrick(unread[n]);
    for (uint32_t b : unread) read_[b] = 1;
    size_t inside = 0;
    for (uint32_t b : bricks)
      for (float v : lattice_[b]) {
        const int k = bin(v);
        inside += k >= ba && k <= bb;
      }
    return double(inside) * stride_ * stride_ * stride_;
  }

 private:
  static constexpr int kBins = 8192;
  int bin(double v) const { return std::clamp(int((v - lo_) / width_), 0, kBins - 1); }
  /// The lattice samples read from brick b (a sample belongs to the brick it is read from).
  void readBrick(uint32_t b) const {
    const Vec3i& bd = fields_.brickDims();
    const Vec3i d = fields_.dims();
    const Vec3i brick = fields_.brickCoords(b);
    const auto range = [&](int brick, int a) {
      const int first = brick * VolumeFields::kBrickCells;
      const int last = brick == bd[a] - 1 ? d[a] : first + VolumeFields::kBrickCells;  // one past
      return std::make_pair((first + stride_ - 1) / stride_ * stride_, last);
    };
    const auto [i0, i1] = range(brick.x(), 0);
    const auto [j0, j1] = range(brick.y(), 1);
    const auto [k0, k1] = range(brick.z(), 2);
    std::vector<float>& out = lattice_[b];
    for (int k = k0; k < k1; k += stride_)
      for (int j = j0; j < j1; j += stride_)
        for (int i = i0; i < i1; i += stride_)
          out.push_back(stride_ == 1 ? fields_.valueAt(i, j, k) : fields_.peekValue(i, j, k));
  }
  const VolumeFields& fields_;
  double lo_, width_;
  int stride_;
  mutable std::vector<std::vector<float>> lattice_;
  mutable std::vector<char> read_;
};

int latticeStride(const Vec3i& d) {
  // A few million samples are plenty for medians and counts: large grids are read sparser.
  const double voxels = double(d.prod()), budget = double(size_t(8) << 20);
  return voxels > budget ? int(std::ceil(std::cbrt(voxels / budget))) : 1;
}

}  // namespace

LevelSetCrossing levelSetCrossing(const VolumeFields& fields, double iso) {
  const Vec3i d = fields.dims();
  const int stride = latticeStride(d);
  std::vector<float> magnitudes;
  // A crossing lies in a brick whose value bound holds the isovalue; no other brick is read.
  std::vector<char> holds(size_t(fields.brickDims().prod()), 0);
  for (uint32_t b : fields.bricksMeeting(iso, iso)) holds[b] = 1;
  for (int k = 0; k + 1 < d.z(); k += stride)
    for (int j = 0; j + 1 < d.y(); j += stride)
      for (int i = 0; i + 1 < d.x(); i += stride) {
        if (!holds[fields.brickOfCell(i, j, k)]) continue;
        float v[8];
        Vec3f g[8];
        fields.cellCorners(i, j, k, v, g);
        const double f = v[0] - iso;
        const bool crosses = f * (v[1] - iso) <= 0 || f * (v[2] - iso) <= 0 || f * (v[4] - iso) <= 0;
        if (crosses) magnitudes.push_back(g[0].norm());
      }
  LevelSetCrossing out;
  out.voxels = magnitudes.size() * size_t(stride) * size_t(stride) * size_t(stride);
  out.medianGradient = median(magnitudes);
  return out;
}

double borderMedian(const ScalarVolume& volume) {
  const Vec3i d = volume.dims;
  std::vector<float> border;
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j) {
      if (k == 0 || j == 0 || k == d.z() - 1 || j == d.y() - 1) {
        for (int i = 0; i < d.x(); ++i) border.push_back(volume.at(i, j, k));
      } else {
        border.push_back(volume.at(0, j, k));
        border.push_back(volume.at(d.x() - 1, j, k));
      }
    }
  return median(border);
}

TransferFunction levelSetTf(const VolumeFields& fields, const ParticleTransferFunction& ptf,
                            std::pair<double, double> valueRange, double background,
                            const LevelSetTfOptions& options) {
  const auto [lo, hi] = valueRange;
  const double span = hi > lo ? hi - lo : 1.0;
  // Light tints that orange particles stand out on; nested level sets get different ones.
  static const Vec3f kTints[] = {{0.80f, 0.83f, 0.90f}, {0.92f, 0.80f, 0.62f}, {0.70f, 0.88f, 0.78f},
                                 {0.90f, 0.72f, 0.80f}};
  const ValueCounts values(fields, lo, hi);
  std::vector<Shell> shells;
  for (const auto& [a, b] : ptf.bands()) {
    // The band's representative level set: its PTF-weighted mean (the peak of an --iso band).
    const double mass = ptf.integral(a, b);
    const double iso = mass > 0 ? ptf.sampleIn(a, b, 0.5) : 0.5 * (a + b);
    const LevelSetCrossing crossing = levelSetCrossing(fields, iso);
    // A shell `shellHalfWidthVoxels` thick along the normal: value half-width = |grad f| x distance.
    double halfWidth = crossing.medianGradient > 0
                           ? crossing.medianGradient * options.shellHalfWidthVoxels * fields.voxel()
                           : 0.01 * span;
    halfWidth = std::clamp(std::max(halfWidth, 0.5 * (b - a)), 1e-4 * span, 0.25 * span);
    // Where a thin structure's edges are steep (CT bone), that value range would also take in the
    // tissue around it: the shell may hold only about as many voxels as a shell that thick has.
    const double allowed = 2.5 * options.shellHalfWidthVoxels * double(std::max<size_t>(crossing.voxels, 1));
    while (halfWidth > 1e-4 * span && values.count(iso - halfWidth, iso + halfWidth) > allowed) halfWidth *= 0.8;
    shells.push_back({iso, halfWidth, kTints[shells.size() % 4]});
  }
  std::sort(shells.begin(), shells.end(), [](const Shell& x, const Shell& y) { return x.iso < y.iso; });
  // Neighbouring shells share the value range between them.
  for (size_t s = 0; s + 1 < shells.size(); ++s) {
    const double gap = shells[s + 1].iso - shells[s].iso;
    shells[s].halfWidth = std::min(shells[s].halfWidth, 0.5 * gap);
    shells[s + 1].halfWidth = std::min(shells[s + 1].halfWidth, 0.5 * gap);
  }
  // The context lies beyond the outermost shell, away from the background value.
  const bool insideAbove = shells.empty() || background <= shells.front().iso;
  const double contextFrom = shells.empty() ? lo
                             : insideAbove ? shells.front().iso + shells.front().halfWidth
                                           : shells.back().iso - shells.back().halfWidth;
  // Sampled densely, then the points a straight line already gives are dropped.
  constexpr int kSamples = 4096;
  std::vector<TransferFunction::Point> dense;
  dense.reserve(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    const double s = lo + span * i / (kSamples - 1);
    Vec4f rgba(0.6f, 0.6f, 0.6f, 0.0f);
    const bool inContext = !shells.empty() && (insideAbove ? s >= contextFrom : s <= contextFrom);
    if (inContext) rgba.w() = options.contextOpacity;
    for (const Shell& shell : shells) {
      const float w = float(std::max(0.0, 1.0 - std::abs(s - shell.iso) / shell.halfWidth));
      const float alpha = w * options.shellOpacity;
      if (alpha > rgba.w()) rgba = Vec4f(shell.color.x(), shell.color.y(), shell.color.z(), alpha);
    }
    dense.push_back({s, rgba});
  }
  // Exact shell peaks and feet, so a narrow shell is not lost between samples.
  for (const Shell& shell : shells) {
    const Vec4f peak(shell.color.x(), shell.color.y(), shell.color.z(), options.shellOpacity);
    dense.push_back({shell.iso, peak});
  }
  std::sort(dense.begin(), dense.end(),
            [](const TransferFunction::Point& x, const TransferFunction::Point& y) { return x.scalar < y.scalar; });
  std::vector<TransferFunction::Point> points;
  for (size_t i = 0; i < dense.size(); ++i) {
    if (i > 0 && i + 1 < dense.size() && !points.empty()) {
      const auto& a = points.back();
      const auto& c = dense[i + 1];
      const double u = c.scalar > a.scalar ? (dense[i].scalar - a.scalar) / (c.scalar - a.scalar) : 0;
      const Vec4f line = a.rgba + float(u) * (c.rgba - a.rgba);
      if ((line - dense[i].rgba).cwiseAbs().maxCoeff() < 1e-5f) continue;
    }
    points.push_back(dense[i]);
  }
  return TransferFunction(points);
}

}  // namespace kinvis
