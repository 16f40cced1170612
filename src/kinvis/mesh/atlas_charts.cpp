// Chart generation for buildAtlas: normal-cone region growing, a fold/overlap check of each
// chart's projection onto its mean-normal plane, and median splits of charts that fail it.
#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

#include "kinvis/core/error.hpp"
#include "kinvis/mesh/atlas_internal.hpp"

namespace kinvis::atlas_detail {

namespace {

// Per-call scratch: face stamps mark membership of the chart being examined.
struct Scratch {
  std::vector<int32_t> stamp;
  int32_t current = 0;
};

Vec3d meanNormal(const TriMesh& mesh, const std::vector<int32_t>& faces) {
  Vec3d sum = Vec3d::Zero();
  for (int32_t f : faces) sum += double(mesh.faceArea(f)) * mesh.faceNormal(f).cast<double>();
  if (sum.norm() < 1e-30) return mesh.faceNormal(faces[0]).cast<double>();
  return sum.normalized();
}

// Orthonormal tangent frame (t1, t2) with t1 x t2 = n, so counter-clockwise faces stay positive.
void tangentFrame(const Vec3d& n, Vec3d& t1, Vec3d& t2) {
  const Vec3d a = std::abs(n.x()) < 0.6 ? Vec3d::UnitX() : Vec3d::UnitY();
  t1 = (a - n * n.dot(a)).normalized();
  t2 = n.cross(t1);
}

// Proper crossing of segments ab and cd (touching and collinear overlap do not count).
bool segmentsCross(const Vec2d& a, const Vec2d& b, const Vec2d& c, const Vec2d& d) {
  const double o1 = signedArea(a, b, c), o2 = signedArea(a, b, d);
  const double o3 = signedArea(c, d, a), o4 = signedArea(c, d, b);
  return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

struct Segment {
  int32_t va, vb;
  Vec2d a, b;
};

// True when two boundary edges of the chart cross in the plane (the projection overlaps itself).
bool boundaryCrosses(const std::vector<Segment>& segs) {
  if (segs.size() < 4) return false;
  Vec2d lo = segs[0].a, hi = segs[0].a;
  for (const Segment& s : segs) {
    lo = lo.cwiseMin(s.a).cwiseMin(s.b);
    hi = hi.cwiseMax(s.a).cwiseMax(s.b);
  }
  const int grid = std::clamp(int(std::sqrt(double(segs.size()))), 1, 512);
  const Vec2d cell = ((hi - lo) / grid).cwiseMax(Vec2d::Constant(1e-30));
  std::vector<std::vector<int32_t>> cells(size_t(grid) * grid);
  auto cellOf = [&](double x, double lox, double c) { return std::clamp(int((x - lox) / c), 0, grid - 1); };
  for (size_t i = 0; i < segs.size(); ++i) {
    const Segment& s = segs[i];
    const int x0 = cellOf(std::min(s.a.x(), s.b.x()), lo.x(), cell.x());
    const int x1 = cellOf(std::max(s.a.x(), s.b.x()), lo.x(), cell.x());
    const int y0 = cellOf(std::min(s.a.y(), s.b.y()), lo.y(), cell.y());
    const int y1 = cellOf(std::max(s.a.y(), s.b.y()), lo.y(), cell.y());
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cells[size_t(y) * grid + x].push_back(int32_t(i));
  }
  for (const auto& list : cells)
    for (size_t i = 0; i < list.size(); ++i)
      for (size_t j = i + 1; j < list.size(); ++j) {
        const Segment &s = segs[list[i]], &t = segs[list[j]];
        if (s.va == t.va || s.va == t.vb || s.vb == t.va || s.vb == t.vb) continue;
        if (segmentsCross(s.a, s.b, t.a, t.b)) return true;
      }
  return false;
}

// Lays out the faces (stamped in scratch) in their mean-normal plane; false when a face is outside
// the normal cone, folds over, or the boundary crosses itself. A single face always succeeds.
bool tryLayout(const TriMesh& mesh, const MeshTopology& topology, const std::vector<int32_t>& faces,
               double cosMax, const Scratch& scratch, ChartLayout& out) {
  const Vec3d n = meanNormal(mesh, faces);
  Vec3d t1, t2;
  tangentFrame(n, t1, t2);
  const bool single = faces.size() == 1;
  auto flat = [&](int32_t v) {
    const Vec3d p = mesh.positions[v].cast<double>();
    return Vec2d(p.dot(t1), p.dot(t2));
  };
  out.faces = faces;
  out.corner.resize(faces.size());
  out.area = 0;
  double flatArea = 0;
  std::vector<Segment> boundary;
  for (size_t i = 0; i < faces.size(); ++i) {
    const int32_t f = faces[i];
    const auto& tri = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) out.corner[i][k] = flat(tri[k]);
    const double a2 = signedArea(out.corner[i][0], out.corner[i][1], out.corner[i][2]);
    if (!single && (mesh.faceNormal(f).cast<double>().dot(n) < cosMax - 1e-9 || !(a2 > 0))) return false;
    out.area += mesh.faceArea(f);
    flatArea += std::abs(a2);
    for (int e = 0; e < 3; ++e) {
      const int32_t g = topology.across[f][e];
      if (g >= 0 && scratch.stamp[g] == scratch.current) continue;
      boundary.push_back({tri[e], tri[(e + 1) % 3], out.corner[i][e], out.corner[i][(e + 1) % 3]});
    }
  }
  if (!single && boundaryCrosses(boundary)) return false;

  // Rotation with the smallest bounding box (tried: the frame's axes and 16 angles from the
  // principal axis), so shelves pack tightly; an area-preserving scale gives every chart the same
  // mean texel density.
  Vec2d mean = Vec2d::Zero();
  for (const auto& c : out.corner) mean += (c[0] + c[1] + c[2]) / 3.0;
  mean /= double(out.corner.size());
  double sxx = 0, syy = 0, sxy = 0;
  for (const auto& c : out.corner)
    for (const Vec2d& p : c) {
      const Vec2d d = p - mean;
      sxx += d.x() * d.x(), syy += d.y() * d.y(), sxy += d.x() * d.y();
    }
  const double principal = 0.5 * std::atan2(2 * sxy, sxx - syy);
  double angle = 0, bestArea = 1e300;
  for (int k = -1; k < 16; ++k) {
    const double a = k < 0 ? 0.0 : principal + k * std::numbers::pi / 32;
    const double cs = std::cos(a), sn = std::sin(a);
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& c : out.corner)
      for (const Vec2d& p : c) {
        const double x = cs * p.x() + sn * p.y(), y = -sn * p.x() + cs * p.y();
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    if ((x1 - x0) * (y1 - y0) < bestArea * (1 - 1e-9)) bestArea = (x1 - x0) * (y1 - y0), angle = a;
  }
  const double cs = std::cos(angle), sn = std::sin(angle);
  const double scale = flatArea > 0 && out.area > 0 ? std::sqrt(out.area / flatArea) : 1.0;
  Vec2d lo = Vec2d::Constant(1e300), hi = Vec2d::Constant(-1e300);
  for (auto& c : out.corner)
    for (Vec2d& p : c) {
      const Vec2d d = p - mean;
      p = scale * Vec2d(cs * d.x() + sn * d.y(), -sn * d.x() + cs * d.y());
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  Vec2d ext = hi - lo;
  const bool turn = ext.y() > ext.x();  // keep the longer side horizontal
  for (auto& c : out.corner)
    for (Vec2d& p : c) p = turn ? Vec2d(hi.y() - p.y(), p.x() - lo.x()) : Vec2d(p - lo);
  out.extent = turn ? Vec2d(ext.y(), ext.x()) : ext;
  return true;
}

// Halves the faces at the median of their centroids along the longer axis of the chart's
// mean-normal plane, then splits each half into connected pieces (charts must be connected).
std::vector<std::vector<int32_t>> split(const TriMesh& mesh, const MeshTopology& topology,
                                        const std::vector<int32_t>& faces, Scratch& scratch) {
  const Vec3d n = meanNormal(mesh, faces);
  Vec3d t1, t2;
  tangentFrame(n, t1, t2);
  std::vector<Vec2d> c(faces.size());
  Vec2d lo = Vec2d::Constant(1e300), hi = Vec2d::Constant(-1e300);
  for (size_t i = 0; i < faces.size(); ++i) {
    const auto& t = mesh.triangles[faces[i]];
    const Vec3d p = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]).cast<double>() / 3;
    c[i] = Vec2d(p.dot(t1), p.dot(t2));
    lo = lo.cwiseMin(c[i]);
    hi = hi.cwiseMax(c[i]);
  }
  const int axis = (hi - lo).x() >= (hi - lo).y() ? 0 : 1;
  std::vector<std::pair<double, int32_t>> key(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) key[i] = {c[i][axis], int32_t(i)};
  const size_t half = faces.size() / 2;
  std::nth_element(key.begin(), key.begin() + half, key.end());
  std::vector<int32_t> side(faces.size(), 0);
  for (size_t i = half; i < key.size(); ++i) side[key[i].second] = 1;

  std::vector<std::vector<int32_t>> pieces;
  for (int s = 0; s < 2; ++s) {
    const int32_t open = ++scratch.current;  // members of this half, not yet in a piece
    for (size_t i = 0; i < faces.size(); ++i)
      if (side[i] == s) scratch.stamp[faces[i]] = open;
    const int32_t done = ++scratch.current;
    for (size_t i = 0; i < faces.size(); ++i) {
      if (side[i] != s || scratch.stamp[faces[i]] != open) continue;
      std::vector<int32_t> piece{faces[i]};
      scratch.stamp[faces[i]] = done;
      for (size_t q = 0; q < piece.size(); ++q)
        for (int e = 0; e < 3; ++e) {
          const int32_t g = topology.across[piece[q]][e];
          if (g >= 0 && scratch.stamp[g] == open) {
            scratch.stamp[g] = done;
            piece.push_back(g);
          }
        }
      pieces.push_back(std::move(piece));
    }
  }
  return pieces;
}

}  // namespace

std::vector<ChartLayout> makeCharts(const TriMesh& mesh, const MeshTopology& topology, double maxAngleDeg) {
  const int32_t nf = mesh.faceCount();
  const double cosMax = std::cos(maxAngleDeg * std::numbers::pi / 180);
  std::vector<Vec3d> normal(nf);
  std::vector<double> area(nf);
  for (int32_t f = 0; f < nf; ++f) {
    normal[f] = mesh.faceNormal(f).cast<double>();
    area[f] = mesh.faceArea(f);
  }

  // Breadth-first growth from the lowest unassigned face; a face joins while its normal is within
  // the cone around the chart's running area-weighted mean normal.
  std::deque<std::vector<int32_t>> work;
  std::vector<uint8_t> assigned(nf, 0);
  for (int32_t seed = 0; seed < nf; ++seed) {
    if (assigned[seed]) continue;
    std::vector<int32_t> faces{seed};
    assigned[seed] = 1;
    Vec3d sum = normal[seed] * std::max(area[seed], 1e-30);
    for (size_t q = 0; q < faces.size(); ++q)
      for (int e = 0; e < 3; ++e) {
        const int32_t g = topology.across[faces[q]][e];
        if (g < 0 || assigned[g] || normal[g].dot(sum.normalized()) < cosMax) continue;
        assigned[g] = 1;
        sum += normal[g] * area[g];
        faces.push_back(g);
      }
    work.push_back(std::move(faces));
  }

  Scratch scratch;
  scratch.stamp.assign(nf, 0);
  std::vector<ChartLayout> charts;
  while (!work.empty()) {
    std::vector<int32_t> faces = std::move(work.front());
    work.pop_front();
    const int32_t id = ++scratch.current;
    for (int32_t f : faces) scratch.stamp[f] = id;
    ChartLayout layout;
    if (tryLayout(mesh, topology, faces, cosMax, scratch, layout)) {
      charts.push_back(std::move(layout));
      continue;
    }
    for (auto& piece : split(mesh, topology, faces, scratch)) work.push_back(std::move(piece));
  }
  return charts;
}

}  // namespace kinvis::atlas_detail
