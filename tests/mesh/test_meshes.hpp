#pragma once
// Small analytic meshes for the mesh tests and the curvature bench: vertices lie exactly on the
// surface (up to float rounding), triangles wind counter-clockwise seen from outside.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis::test {

/// A torus (major radius R around z, minor radius r) sampled on a nu x nv parameter grid, with the
/// (u, v) parameters of each vertex so the exact curvature can be evaluated.
struct TorusMesh {
  TriMesh mesh;
  std::vector<double> u, v;  ///< per-vertex parameters: u around z, v around the tube, radians
  double R = 1, r = 0.4;

  /// Exact unit first principal direction at vertex i (along the tube circle: |k| = 1/r is the
  /// largest when R > 2r).
  Vec3d exactD1(int32_t i) const {
    return Vec3d(-std::sin(v[i]) * std::cos(u[i]), -std::sin(v[i]) * std::sin(u[i]),
                 std::cos(v[i]));
  }
  /// Exact curvature along the tube circle, 1/world units (convex: positive).
  double exactK1(int32_t) const { return 1 / r; }
  /// Exact curvature along the u circles.
  double exactK2(int32_t i) const { return std::cos(v[i]) / (R + r * std::cos(v[i])); }
};

/// Torus grid. jitter > 0 moves each vertex's (u, v) by up to +-jitter grid steps (uniform) and
/// picks each quad's diagonal at random, giving an irregular triangulation still exactly on the
/// surface; jitter = 0 gives the regular one (all diagonals the same way).
inline TorusMesh makeTorus(int nu, int nv, double R = 1, double r = 0.4, double jitter = 0,
                           uint32_t seed = 1) {
  TorusMesh t;
  t.R = R;
  t.r = r;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1, 1);
  const double du = 2 * M_PI / nu, dv = 2 * M_PI / nv;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = (i + jitter * uni(rng)) * du, v = (j + jitter * uni(rng)) * dv;
      t.u.push_back(u);
      t.v.push_back(v);
      t.mesh.positions.emplace_back(float((R + r * std::cos(v)) * std::cos(u)),
                                    float((R + r * std::cos(v)) * std::sin(u)),
                                    float(r * std::sin(v)));
    }
  auto id = [&](int i, int j) { return int32_t(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (jitter > 0 && (rng() & 1)) {
        t.mesh.triangles.push_back({a, b, d});
        t.mesh.triangles.push_back({b, c, d});
      } else {
        t.mesh.triangles.push_back({a, b, c});
        t.mesh.triangles.push_back({a, c, d});
      }
    }
  return t;
}

/// Open cylinder of radius r around z, z in [0, height], na vertices around and nz rows.
inline TriMesh makeCylinder(double r, double height, int na, int nz) {
  TriMesh m;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < na; ++i) {
      const double a = 2 * M_PI * i / na;
      m.positions.emplace_back(float(r * std::cos(a)), float(r * std::sin(a)),
                               float(height * k / (nz - 1)));
    }
  for (int k = 0; k + 1 < nz; ++k)
    for (int i = 0; i < na; ++i) {
      const int32_t a = k * na + i, b = k * na + (i + 1) % na;
      const int32_t c = b + na, d = a + na;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

/// UV sphere of radius r centred at the origin (nl latitude rings between the two poles).
inline TriMesh makeSphere(double r, int na, int nl) {
  TriMesh m;
  m.positions.emplace_back(0.f, 0.f, float(-r));
  for (int l = 1; l < nl; ++l) {
    const double th = M_PI * l / nl - M_PI / 2;
    for (int i = 0; i < na; ++i) {
      const double a = 2 * M_PI * i / na;
      m.positions.emplace_back(float(r * std::cos(th) * std::cos(a)),
                               float(r * std::cos(th) * std::sin(a)), float(r * std::sin(th)));
    }
  }
  m.positions.emplace_back(0.f, 0.f, float(r));
  const int32_t top = m.vertexCount() - 1;
  auto ring = [&](int l, int i) { return int32_t(1 + (l - 1) * na + (i % na)); };
  for (int i = 0; i < na; ++i) m.triangles.push_back({0, ring(1, i + 1), ring(1, i)});
  for (int l = 1; l + 1 < nl; ++l)
    for (int i = 0; i < na; ++i) {
      m.triangles.push_back({ring(l, i), ring(l, i + 1), ring(l + 1, i + 1)});
      m.triangles.push_back({ring(l, i), ring(l + 1, i + 1), ring(l + 1, i)});
    }
  for (int i = 0; i < na; ++i) m.triangles.push_back({top, ring(nl - 1, i), ring(nl - 1, i + 1)});
  return m;
}

/// Flat n x n grid in the z = 0 plane, unit spacing.
inline TriMesh makePlane(int n) {
  TriMesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) m.positions.emplace_back(float(i), float(j), 0.f);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int32_t a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

}  // namespace kinvis::test
