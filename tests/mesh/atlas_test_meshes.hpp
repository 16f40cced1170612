#pragma once
// Meshes and helpers for the atlas and surface-splat tests.
#include <cmath>
#include <string>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/mesh/atlas.hpp"
#include "kinvis/mesh/topology.hpp"

namespace kinvis::test {

/// A builtin mesh from its spec ("builtin:sphere?n=8").
inline TriMesh make(const std::string& spec) { return makeBuiltinMesh(parseBuiltinSpec(spec)); }

/// buildAtlas with the mesh's own topology.
inline SurfaceAtlas atlasOf(const TriMesh& mesh, const AtlasOptions& options) {
  return buildAtlas(mesh, MeshTopology::build(mesh), options);
}

/// Signed area of face f in the atlas, texels^2 (positive = counter-clockwise).
inline double uvArea(const SurfaceAtlas& atlas, int32_t f) {
  const auto& t = atlas.uv[f];
  return 0.5 * (double(t[1].x() - t[0].x()) * (t[2].y() - t[0].y()) -
                double(t[1].y() - t[0].y()) * (t[2].x() - t[0].x()));
}

/// Unit square in z = 0 with a tiny triangle (side ~`side`) at its centre as face 0, joined to the
/// corners by six thin and two large faces; all counter-clockwise seen from +z.
inline TriMesh squareAroundTinyTriangle(float side) {
  TriMesh m;
  const float h = side / 2;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},                          // a b c d
                 {0.5f, 0.5f - h, 0}, {0.5f + h, 0.5f + h, 0}, {0.5f - h, 0.5f + h, 0}};  // q1 q2 q3
  m.triangles = {{4, 5, 6}, {0, 1, 4}, {1, 5, 4}, {1, 2, 5}, {2, 6, 5}, {2, 3, 6}, {3, 0, 6}, {0, 4, 6}};
  return m;
}

/// n x n grid of the unit square in z = 0 whose corner UVs are the xy positions (valid file UVs).
inline TriMesh planeWithUvs(int n) {
  TriMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(float(i) / n, float(j) / n, 0.f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  for (const auto& t : m.triangles) {
    std::array<Vec2f, 3> uv;
    for (int k = 0; k < 3; ++k) uv[k] = m.positions[t[k]].head<2>();
    m.cornerUvs.push_back(uv);
  }
  return m;
}

}  // namespace kinvis::test
