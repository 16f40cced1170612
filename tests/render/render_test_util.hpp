#pragma once
// Helpers for the render tests: a unit icosphere, hand-filled particle snapshots, and pixel
// measurements (coverage, colour in a region) so images are checked by properties, not goldens.
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "kinvis/look/appearance.hpp"
#include "kinvis/mesh/tri_mesh.hpp"
#include "kinvis/particles/particle_set.hpp"
#include "kinvis/render/camera.hpp"
#include "kinvis/render/image.hpp"

namespace kinvis::test {

/// Unit sphere at the origin: icosahedron subdivided `levels` times, outward normals.
inline TriMesh icosphere(int levels) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  TriMesh m;
  for (Vec3f p : {Vec3f(-1, t, 0), Vec3f(1, t, 0), Vec3f(-1, -t, 0), Vec3f(1, -t, 0),
                  Vec3f(0, -1, t), Vec3f(0, 1, t), Vec3f(0, -1, -t), Vec3f(0, 1, -t),
                  Vec3f(t, 0, -1), Vec3f(t, 0, 1), Vec3f(-t, 0, -1), Vec3f(-t, 0, 1)})
    m.positions.push_back(p.normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.positions.push_back((m.positions[a] + m.positions[b]).normalized());
      return mid[key] = int(m.positions.size()) - 1;
    };
    std::vector<std::array<int32_t, 3>> next;
    for (auto [a, b, c] : m.triangles) {
      const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  return m;
}

/// A snapshot of n particles with ids 0..n-1 (positions and directions set later).
inline ParticleSet particles(size_t n) {
  ParticleSet p;
  p.resize(n);
  for (size_t i = 0; i < n; ++i) {
    p.id[i] = uint32_t(i);
    p.face[i] = -1;
  }
  return p;
}

/// Frames whose normals are the unit position (a sphere at the origin), curvature 1.
inline LocalFrames sphereFrames(const ParticleSet& p) {
  LocalFrames f;
  f.resize(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3f n = p.position(i).normalized();
    f.nx[i] = n.x(), f.ny[i] = n.y(), f.nz[i] = n.z();
    f.cx[i] = 1, f.cy[i] = 0, f.cz[i] = 0;
    f.k1[i] = f.k2[i] = 1;
    f.anisotropy[i] = 0;
    f.gradientMagnitude[i] = 1;
  }
  return f;
}

/// Pixel (column, row from the top) where world point p lands.
inline Vec2f project(const CameraView& view, const Vec3f& p) {
  const Vec4f c = view.clipFromWorld() * Vec4f(p.x(), p.y(), p.z(), 1.0f);
  const float x = c.x() / c.w(), y = c.y() / c.w();
  return Vec2f((0.5f * x + 0.5f) * float(view.width), (0.5f - 0.5f * y) * float(view.height));
}

/// Number of pixels whose colour differs from `b` by more than `tolerance` in any channel.
inline int differingPixels(const Image& a, const Image& b, float tolerance = 0.02f) {
  int count = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if ((a.at(x, y) - b.at(x, y)).cwiseAbs().maxCoeff() > tolerance) ++count;
  return count;
}

/// Extent (max - min) in x and y of the pixels where a and b differ.
inline Vec2f differenceExtent(const Image& a, const Image& b, float tolerance = 0.02f) {
  Vec2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if ((a.at(x, y) - b.at(x, y)).cwiseAbs().maxCoeff() > tolerance) {
        lo = lo.cwiseMin(Vec2f(float(x), float(y)));
        hi = hi.cwiseMax(Vec2f(float(x), float(y)));
      }
  return hi.x() >= lo.x() ? Vec2f(hi - lo) : Vec2f(0, 0);
}

}  // namespace kinvis::test
