#include "kinvis/bake/surface_splat.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {

// Squared distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
float distanceToTriangle2(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const Vec3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Vec3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).squaredNorm();
  const Vec3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).squaredNorm();
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).squaredNorm();
  const float denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return std::min({ap.squaredNorm(), bp.squaredNorm(), cp.squaredNorm()});
  const float v = vb / denom, w = vc / denom;
  return (p - (a + ab * v + ac * w)).squaredNorm();
}

// Faces already visited by one splat: a short list, a hash set once the disc spans many faces.
class VisitedFaces {
 public:
  bool insert(int32_t f) {
    if (set_.empty()) {
      if (std::find(list_.begin(), list_.end(), f) != list_.end()) return false;
      list_.push_back(f);
      if (list_.size() > 32) set_.insert(list_.begin(), list_.end());
      return true;
    }
    return set_.insert(f).second;
  }

 private:
  std::vector<int32_t> list_;
  std::unordered_set<int32_t> set_;
};

}  // namespace

float splatWeight(float distance, float radius) {
  if (!(distance < radius)) return 0;
  const float inner = kSplatSoftEdgeStart * radius;
  if (distance <= inner) return 1;
  const float t = (distance - inner) / (radius - inner);
  return 1 - t * t * (3 - 2 * t);
}

SurfaceSplatter::SurfaceSplatter(const TriMesh& mesh, const MeshTopology& topology, const SurfaceAtlas& atlas)
    : size_(atlas.size), across_(topology.across) {
  KINVIS_CHECK(int32_t(topology.across.size()) == mesh.faceCount(), "topology built for another mesh");
  const int32_t nf = mesh.faceCount();
  AtlasTexels texels = rasterizeAtlas(mesh, atlas);
  texelFace_ = std::move(texels.face);
  faces_.resize(nf);
  for (auto& m : faces_) m.box = {size_, size_, -1, -1};
  for (size_t t = 0; t < texelFace_.size(); ++t)
    if (const int32_t f = texelFace_[t]; f >= 0) {
      auto& b = faces_[f].box;
      const int i = int(t % size_), j = int(t / size_);
      b = {std::min(b[0], i), std::min(b[1], j), std::max(b[2], i), std::max(b[3], j)};
    }
  for (int32_t f = 0; f < nf; ++f) {
    FaceMap& m = faces_[f];
    for (int k = 0; k < 3; ++k) m.corner[k] = mesh.positions[mesh.triangles[f][k]], m.uv[k] = atlas.uv[f][k];
    // toUv = T (E^T E)^-1 E^T with E the world edge vectors and T the texel edge vectors.
    Eigen::Matrix<double, 3, 2> e;
    e << (m.corner[1] - m.corner[0]).cast<double>(), (m.corner[2] - m.corner[0]).cast<double>();
    Eigen::Matrix2d t;
    t << (m.uv[1] - m.uv[0]).cast<double>(), (m.uv[2] - m.uv[0]).cast<double>();
    const Eigen::Matrix2d g = e.transpose() * e;
    if (std::abs(g.determinant()) > 1e-30) {
      const Eigen::Matrix<double, 2, 3> j = t * g.inverse() * e.transpose();
      m.toUv = j.cast<float>();
      const Eigen::Matrix2d jj = j * j.transpose();
      const double half = 0.5 * jj.trace(), disc = std::sqrt(std::max(0.0, half * half - jj.determinant()));
      m.stretch = float(std::sqrt(half + disc));
    } else {
      m.toUv.setZero();
      m.stretch = 0;
    }
  }

  dilation_ = gutterSources(texelFace_, size_, atlas.gutter);
}

std::vector<std::array<int32_t, 2>> gutterSources(const std::vector<int32_t>& texelFace, int size, int gutter) {
  KINVIS_CHECK(texelFace.size() == size_t(size) * size_t(size), "texel faces of another atlas size");
  std::vector<std::array<int32_t, 2>> pairs;
  // Gutter sources: ring by ring outward from the owned texels, each empty texel copies the owned
  // texel its first already-reached neighbour copies (edge neighbours before diagonal ones).
  const int n = size;
  std::vector<int32_t> source(texelFace.size(), -1);
  std::vector<int32_t> frontier;
  for (size_t t = 0; t < texelFace.size(); ++t)
    if (texelFace[t] >= 0) source[t] = int32_t(t), frontier.push_back(int32_t(t));
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1}, kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  for (int ring = 0; ring < gutter && !frontier.empty(); ++ring) {
    std::vector<int32_t> next;
    for (int32_t t : frontier)
      for (int d = 0; d < 8; ++d) {
        const int i = t % n + kDx[d], j = t / n + kDy[d];
        if (i < 0 || j < 0 || i >= n || j >= n) continue;
        const int32_t q = j * n + i;
        if (source[q] == -1) source[q] = -2, next.push_back(q);  // reached this ring
      }
    std::sort(next.begin(), next.end());
    std::vector<std::array<int32_t, 2>> ringPairs;
    for (int32_t q : next) {
      for (int d = 0; d < 8; ++d) {
        const int i = q % n + kDx[d], j = q / n + kDy[d];
        if (i < 0 || j < 0 || i >= n || j >= n) continue;
        const int32_t s = source[j * n + i];
        if (s >= 0) {
          ringPairs.push_back({q, s});
          break;
        }
      }
    }
    for (const auto& [q, s] : ringPairs) source[q] = s;
    pairs.insert(pairs.end(), ringPairs.begin(), ringPairs.end());
    frontier = std::move(next);
  }
  return pairs;
}

void SurfaceSplatter::splat(int32_t face, float u, float v, float radius, float* coverage) const {
  if (face < 0 || face >= int32_t(faces_.size()) || !(radius > 0)) return;
  const auto& c0 = faces_[face].corner;
  const Vec3f centre = (1 - u - v) * c0[0] + u * c0[1] + v * c0[2];
  const float r2 = radius * radius;
  VisitedFaces visited;
  visited.insert(face);
  std::vector<int32_t> stack{face};
  while (!stack.empty()) {
    const int32_t f = stack.back();
    stack.pop_back();
    const FaceMap& m = faces_[f];
    // Texels of f within the disc's texel-space bounds (the centre projected into f's plane; a
    // degenerate map falls back to all of f's texels).
    const Vec2f c = m.uv[0] + m.toUv * (centre - m.corner[0]);
    const float reach = m.stretch > 0 ? radius * m.stretch + 1 : float(size_);
    const int i0 = std::max(m.box[0], int(std::floor(c.x() - reach))), i1 = std::min(m.box[2], int(c.x() + reach));
    const int j0 = std::max(m.box[1], int(std::floor(c.y() - reach))), j1 = std::min(m.box[3], int(c.y() + reach));
    const Vec2f a = m.uv[0], b = m.uv[1], d = m.uv[2];
    const float area2 = (b.x() - a.x()) * (d.y() - a.y()) - (b.y() - a.y()) * (d.x() - a.x());
    const float inv = area2 != 0 ? 1 / area2 : 0.f;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const size_t t = size_t(j) * size_ + i;
        if (texelFace_[t] != f) continue;
        // The texel centre's surface point: barycentric weights clamped to the face (texels
        // a tiny face took over lie just outside it).
        const float px = i + 0.5f, py = j + 0.5f;
        float w1 = area2 != 0 ? ((px - a.x()) * (d.y() - a.y()) - (py - a.y()) * (d.x() - a.x())) * inv : 1 / 3.f;
        float w2 = area2 != 0 ? ((b.x() - a.x()) * (py - a.y()) - (b.y() - a.y()) * (px - a.x())) * inv : 1 / 3.f;
        w1 = std::max(w1, 0.f), w2 = std::max(w2, 0.f);
        float w0 = std::max(1 - w1 - w2, 0.f);
        const float sum = w0 + w1 + w2;
        w0 /= sum, w1 /= sum, w2 /= sum;
        const Vec3f p = w0 * m.corner[0] + w1 * m.corner[1] + w2 * m.corner[2];
        const float d2 = (p - centre).squaredNorm();
        if (d2 >= r2) continue;
        float& cov = coverage[t];
        cov = std::max(cov, splatWeight(std::sqrt(d2), radius));
      }
    for (int e = 0; e < 3; ++e) {
      const int32_t g = across_[f][e];
      if (g < 0) continue;
      const auto& cg = faces_[g].corner;
      if (distanceToTriangle2(centre, cg[0], cg[1], cg[2]) >= r2 || !visited.insert(g)) continue;
      stack.push_back(g);
    }
  }
}

void SurfaceSplatter::dilate(float* coverage) const {
  for (const auto& [to, from] : dilation_) coverage[to] = coverage[from];
}

}  // namespace kinvis
