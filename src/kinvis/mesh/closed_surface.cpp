#include "kinvis/mesh/closed_surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <unordered_map>

namespace kinvis {

namespace {

struct PositionHash {
  size_t operator()(const Vec3f& p) const {
    size_t h = 0;
    for (int i = 0; i < 3; ++i) {
      const float v = p[i] == 0.f ? 0.f : p[i];  // +0 and -0 are one position
      uint32_t bits;
      std::memcpy(&bits, &v, 4);
      h = h * 0x9e3779b97f4a7c15ull + bits;
    }
    return h;
  }
};

int32_t findRoot(std::vector<int32_t>& parent, int32_t f) {
  while (parent[f] != f) f = parent[f] = parent[parent[f]];
  return f;
}

}  // namespace

int32_t equalPositionClasses(const std::vector<Vec3f>& positions, std::vector<int32_t>& classOf) {
  std::unordered_map<Vec3f, int32_t, PositionHash> first;
  first.reserve(positions.size());
  classOf.resize(positions.size());
  for (size_t v = 0; v < positions.size(); ++v)
    classOf[v] = first.try_emplace(positions[v], int32_t(first.size())).first->second;
  return int32_t(first.size());
}

ClosedSurface findClosedSurface(const std::vector<Vec3f>& positions,
                                const std::vector<std::array<int32_t, 3>>& triangles) {
  ClosedSurface result;
  std::vector<int32_t> classOf;
  equalPositionClasses(positions, classOf);

  // Directed edges (from, to) of the non-degenerate faces, sorted: each must meet its reverse
  // exactly once.
  struct Edge {
    uint64_t key;  ///< from << 32 | to, in position classes
    int32_t face;
  };
  auto degenerate = [&](const std::array<int32_t, 3>& t) {
    return classOf[t[0]] == classOf[t[1]] || classOf[t[1]] == classOf[t[2]] ||
           classOf[t[0]] == classOf[t[2]];
  };
  std::vector<Edge> edges;
  edges.reserve(3 * triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f) {
    if (degenerate(triangles[f])) continue;
    const int32_t c[3] = {classOf[triangles[f][0]], classOf[triangles[f][1]],
                          classOf[triangles[f][2]]};
    for (int k = 0; k < 3; ++k)
      edges.push_back({uint64_t(uint32_t(c[k])) << 32 | uint32_t(c[(k + 1) % 3]), int32_t(f)});
  }
  if (edges.empty()) return result;
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.key < b.key; });

  std::vector<int32_t> parent(triangles.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t i = 0; i < edges.size(); ++i) {
    if (i + 1 < edges.size() && edges[i + 1].key == edges[i].key) return result;  // same way twice
    const uint64_t reverse = edges[i].key << 32 | edges[i].key >> 32;
    const auto it = std::lower_bound(edges.begin(), edges.end(), reverse,
                                     [](const Edge& e, uint64_t k) { return e.key < k; });
    if (it == edges.end() || it->key != reverse) return result;  // boundary
    parent[findRoot(parent, edges[i].face)] = findRoot(parent, it->face);
  }

  // Signed volume of each component (about the box centre, in double), and its size for scale.
  Box3 box;
  for (const Vec3f& p : positions) box.extend(p);
  const Vec3d centre = box.center().cast<double>();
  std::unordered_map<int32_t, double> volume;
  for (size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    if (degenerate(t)) continue;
    const Vec3d a = positions[t[0]].cast<double>() - centre,
                b = positions[t[1]].cast<double>() - centre,
                c = positions[t[2]].cast<double>() - centre;
    volume[findRoot(parent, int32_t(f))] += a.dot(b.cross(c)) / 6.0;
  }
  const double diagonal = box.diagonal();
  const double minVolume = 1e-9 * diagonal * diagonal * diagonal;
  for (const auto& [root, v] : volume)
    if (std::abs(v) <= minVolume) return result;

  result.closed = true;
  result.reversed.assign(triangles.size(), 0);
  for (size_t f = 0; f < triangles.size(); ++f) {
    const auto it = volume.find(findRoot(parent, int32_t(f)));
    result.reversed[f] = it != volume.end() && it->second < 0 ? 1 : 0;
  }
  return result;
}

}  // namespace kinvis
