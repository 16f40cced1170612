#pragma once
// Pieces of buildAtlas shared by its source files (not part of the public API).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "kinvis/mesh/atlas.hpp"

namespace kinvis::atlas_detail {

/// One generated chart, laid out flat in world units before packing.
struct ChartLayout {
  std::vector<int32_t> faces;                // mesh faces of the chart
  std::vector<std::array<Vec2d, 3>> corner;  // per chart face: corner positions, world units, min at (0,0)
  Vec2d extent{Vec2d::Zero()};               // width (>= height) and height, world units
  double area = 0;                           // surface area of the chart, world units^2
};

/// Grows charts over face adjacency within the normal cone, splits any whose projection folds or
/// overlaps, and lays each out in its mean-normal plane (principal axis along x, area kept).
std::vector<ChartLayout> makeCharts(const TriMesh& mesh, const MeshTopology& topology, double maxAngleDeg);

/// Signed area of the 2-D triangle (a, b, c): positive when counter-clockwise.
inline double signedArea(const Vec2d& a, const Vec2d& b, const Vec2d& c) {
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

/// Signed area of the 2-D triangle (a, b, c) in single precision inputs.
inline double signedArea(const Vec2f& a, const Vec2f& b, const Vec2f& c) {
  return signedArea(Vec2d(a.cast<double>()), Vec2d(b.cast<double>()), Vec2d(c.cast<double>()));
}

/// Calls fn(i, j, w0, w1, w2) for every texel (i, j) of a size^2 atlas whose centre lies in the
/// texel-space triangle (a, b, c) (either orientation); w are the centre's barycentric weights.
/// A centre counts when all three weights are >= inset: inset > 0 is a strict inside test,
/// inset < 0 also takes centres just outside, so shared edges leave no gaps.
template <class Fn>
void forEachTexelIn(const Vec2f& a, const Vec2f& b, const Vec2f& c, int size, double inset, Fn&& fn) {
  const double ax = a.x(), ay = a.y(), bx = b.x(), by = b.y(), cx = c.x(), cy = c.y();
  const double area2 = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  if (area2 == 0 || !std::isfinite(area2)) return;
  const double inv = 1 / area2, eps = inset;
  const int i0 = std::max(0, int(std::floor(std::min({ax, bx, cx}) - 0.5)));
  const int i1 = std::min(size - 1, int(std::ceil(std::max({ax, bx, cx}) - 0.5)));
  const int j0 = std::max(0, int(std::floor(std::min({ay, by, cy}) - 0.5)));
  const int j1 = std::min(size - 1, int(std::ceil(std::max({ay, by, cy}) - 0.5)));
  for (int j = j0; j <= j1; ++j) {
    const double py = j + 0.5;
    for (int i = i0; i <= i1; ++i) {
      const double px = i + 0.5;
      const double w0 = ((bx - px) * (cy - py) - (by - py) * (cx - px)) * inv;
      const double w1 = ((cx - px) * (ay - py) - (cy - py) * (ax - px)) * inv;
      const double w2 = 1 - w0 - w1;
      if (w0 >= eps && w1 >= eps && w2 >= eps) fn(i, j, w0, w1, w2);
    }
  }
}

}  // namespace kinvis::atlas_detail
