#include "kinvis/particles/level_set_line_field.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/core/parallel.hpp"
#include "kinvis/volume/level_set_curvature.hpp"

namespace kinvis {
namespace {

constexpr float kSigmaOfDiagonal = 1.0f / 20;  // the smoothing scale, of the box diagonal
constexpr float kNodesPerSigma = 3;
constexpr float kTruncate = 3;  // the Gaussian is cut at 3 sigma
// Confidence below which a node counts as having no direction: it adds to W as if with this
// confidence, so that directions made only of noise (the grid's, on a sphere) do not look coherent.
constexpr float kNoDirection = 0.01f;

/// Convolves the node records along one axis with a Gaussian of `sigma` nodes, zero outside.
void blurAxis(std::vector<std::array<float, 7>>& nodes, const Vec3i& dims, int axis, float sigma) {
  const int radius = std::max(1, int(std::ceil(kTruncate * sigma)));
  std::vector<float> kernel(size_t(2 * radius + 1));
  for (int d = -radius; d <= radius; ++d) kernel[size_t(d + radius)] = std::exp(-0.5f * float(d * d) / (sigma * sigma));
  const int n = dims[axis];
  const Vec3i stride(1, dims.x(), dims.x() * dims.y());
  const int lines = dims.x() * dims.y() * dims.z() / n;
  const std::vector<std::array<float, 7>> in = nodes;
#pragma omp parallel for schedule(static) if (lines >= 64)
  for (int line = 0; line < lines; ++line) {
    // The line's first node: the other two axes' indices from `line`.
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const int i1 = line % dims[a1], i2 = line / dims[a1];
    const size_t base = size_t(i1) * size_t(stride[a1]) + size_t(i2) * size_t(stride[a2]);
    for (int i = 0; i < n; ++i) {
      std::array<float, 7> sum{};
      for (int d = std::max(-radius, -i); d <= std::min(radius, n - 1 - i); ++d) {
        const std::array<float, 7>& v = in[base + size_t(i + d) * size_t(stride[axis])];
        const float w = kernel[size_t(d + radius)];
        for (int e = 0; e < 7; ++e) sum[e] += w * v[e];
      }
      nodes[base + size_t(i) * size_t(stride[axis])] = sum;
    }
  }
}

}  // namespace

GridLineField::GridLineField(const VolumeFields& fields, float flat) {
  const Vec3i& d = fields.dims();
  const Vec3f o = fields.worldFromIndex(Vec3f::Zero());
  const float diagonal = (fields.worldFromIndex((d - Vec3i::Ones()).cast<float>()) - o).norm();
  const float sigma = kSigmaOfDiagonal * diagonal;
  step_ = std::max(1.0f, sigma / (kNodesPerSigma * fields.voxel()));
  for (int a = 0; a < 3; ++a) dims_[a] = int(std::floor(float(d[a] - 1) / step_)) + 1;
  origin_ = o;
  Mat3f indexFromWorld;
  for (int a = 0; a < 3; ++a) indexFromWorld.col(a) = fields.indexFromWorld(o + Vec3f::Unit(a));
  nodeFromWorld_ = indexFromWorld / step_;

  // Each node's level-set frame: c_m Q and c_m / 2.
  const size_t count = size_t(dims_.x()) * size_t(dims_.y()) * size_t(dims_.z());
  nodes_.assign(count, {});
#pragma omp parallel for schedule(static) if (count >= kParallelMin)
  for (size_t lin = 0; lin < count; ++lin) {
    const int i = int(lin % size_t(dims_.x())), j = int((lin / size_t(dims_.x())) % size_t(dims_.y())),
              k = int(lin / (size_t(dims_.x()) * size_t(dims_.y())));
    const Vec3f q = (step_ * Vec3f(float(i), float(j), float(k))).cwiseMin((d - Vec3i::Ones()).cast<float>());
    float f, h[6];
    Vec3f g;
    fields.peekSample(fields.worldFromIndex(q), f, g, h);  // sparse nodes: bricks are not kept for them
    const LevelSetFrame fr = levelSetFrame(g, h, flat);
    const Vec3f d1 = fr.dir1, d2 = fr.normal.cross(fr.dir1);
    const float c = fr.anisotropy;
    std::array<float, 7>& out = nodes_[lin];
    const int rows[6] = {0, 0, 0, 1, 1, 2}, cols[6] = {0, 1, 2, 1, 2, 2};
    for (int e = 0; e < 6; ++e) out[e] = 0.5f * c * (d1[rows[e]] * d1[cols[e]] - d2[rows[e]] * d2[cols[e]]);
    out[6] = 0.5f * std::max(c, kNoDirection);
  }
  for (int a = 0; a < 3; ++a) {
    const float spacing = (fields.worldFromIndex(Vec3f::Unit(a)) - o).norm();
    blurAxis(nodes_, dims_, a, sigma / (spacing * step_));
  }
}

LineDirection GridLineField::at(const Vec3f& p, const Vec3f& n) const {
  const Vec3f q = (nodeFromWorld_ * (p - origin_)).cwiseMax(Vec3f::Zero()).cwiseMin((dims_ - Vec3i::Ones()).cast<float>());
  const Vec3i base = q.cast<int>().cwiseMin(dims_ - Vec3i::Constant(2)).cwiseMax(Vec3i::Zero());
  const Vec3f t = q - base.cast<float>();
  std::array<float, 6> x{};
  float weight = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec3i at = (base + Vec3i(c & 1, (c >> 1) & 1, c >> 2)).cwiseMin(dims_ - Vec3i::Ones());
    const float w = (c & 1 ? t.x() : 1 - t.x()) * ((c >> 1) & 1 ? t.y() : 1 - t.y()) * (c >> 2 ? t.z() : 1 - t.z());
    const std::array<float, 7>& v =
        nodes_[(size_t(at.z()) * size_t(dims_.y()) + size_t(at.y())) * size_t(dims_.x()) + size_t(at.x())];
    for (int e = 0; e < 6; ++e) x[e] += w * v[e];
    weight += w * v[6];
  }
  return lineDirection(x, weight, n);
}

}  // namespace kinvis
