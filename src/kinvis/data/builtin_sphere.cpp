// The paper's distorted sphere (Sec. VI lists a 15,872-polygon one): a geodesic icosphere
// displaced radially by a sum of smooth random bumps, so curvature directions are well defined;
// and the same geodesic sphere scaled into a triaxial ellipsoid (curvature that varies smoothly
// over a factor of about ten, four umbilic points).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinvis/data/builtin_mesh_parts.hpp"

namespace kinvis::builtin {

namespace {

// The 12 icosahedron vertices (unnormalised) and 20 faces.
const double kPhi = (1.0 + std::sqrt(5.0)) / 2.0;
const Vec3d kIcoVertices[12] = {{-1, kPhi, 0}, {1, kPhi, 0},  {-1, -kPhi, 0}, {1, -kPhi, 0},
                                {0, -1, kPhi}, {0, 1, kPhi},  {0, -1, -kPhi}, {0, 1, -kPhi},
                                {kPhi, 0, -1}, {kPhi, 0, 1},  {-kPhi, 0, -1}, {-kPhi, 0, 1}};
const int kIcoFaces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                              {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                              {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                              {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};

// The unit geodesic sphere of frequency n (20 n^2 triangles), welded, outward.
TriMesh geodesicSphere(int n) {
  // Geodesic subdivision: point (a, b, c) of a face is (a A + b B + c C) / n. Points on a shared
  // edge get bit-identical coordinates from both faces (the sum of two terms commutes), so an
  // exact weld joins them.
  TriMesh mesh;
  for (const auto& face : kIcoFaces) {
    Vec3d A = kIcoVertices[face[0]], B = kIcoVertices[face[1]], C = kIcoVertices[face[2]];
    if ((B - A).cross(C - A).dot(A + B + C) < 0) std::swap(B, C);  // outward orientation
    const int32_t base = mesh.vertexCount();
    auto id = [&](int i, int j) {  // i steps towards B, j towards C; row-major, i + j <= n
      return base + int32_t(j * (n + 1) - j * (j - 1) / 2 + i);
    };
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i + j <= n; ++i) {
        const Vec3d p = (double(n - i - j) * A + double(i) * B + double(j) * C) / double(n);
        mesh.positions.push_back(p.normalized().cast<float>());
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        if (i + j + 1 < n) mesh.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
  }
  cleanMesh(mesh, CleanOptions{.weld = true, .dropUnused = true});
  return mesh;
}

}  // namespace

TriMesh makeSphere(const BuiltinSpec& spec) {
  spec.rejectUnused({"n", "seed", "amp", "bumps"});
  const int n = int(spec.getInt("n", 28, 1, 1024));
  const uint64_t seed = spec.getUint("seed", 1);
  const double amp = spec.getDouble("amp", 0.12, 0.0, 0.5);
  const int bumpCount = int(spec.getInt("bumps", 14, 0, 1000));
  TriMesh mesh = geodesicSphere(n);

  // Smooth bumps: d(p) = sum_k w_k exp(-(1 - p.c_k) / s_k^2), then scaled so max |d| = amp.
  struct Bump {
    Vec3d center;
    double width2, weight;
  };
  std::vector<Bump> bumps;
  Rng rng(seed, 0x5e0e);
  for (int k = 0; k < bumpCount; ++k) {
    Vec3d c(rng.normal(), rng.normal(), rng.normal());
    if (c.norm() < 1e-9) c = Vec3d::UnitZ();
    const double width = 0.3 + 0.3 * rng.uniformDouble();  // angular size, radians
    const double weight = (0.5 + 0.5 * rng.uniformDouble()) * (rng.uniform() < 0.5f ? -1 : 1);
    bumps.push_back({c.normalized(), width * width, weight});
  }
  std::vector<double> d(mesh.positions.size(), 0.0);
  double maxAbs = 0;
  for (size_t v = 0; v < d.size(); ++v) {
    const Vec3d p = mesh.positions[v].cast<double>();
    for (const Bump& b : bumps) d[v] += b.weight * std::exp(-(1.0 - p.dot(b.center)) / b.width2);
    maxAbs = std::max(maxAbs, std::abs(d[v]));
  }
  const double scale = maxAbs > 0 ? amp / maxAbs : 0.0;
  for (size_t v = 0; v < d.size(); ++v)
    mesh.positions[v] = (mesh.positions[v].cast<double>() * (1.0 + scale * d[v])).cast<float>();
  return mesh;
}

TriMesh makeEllipsoid(const BuiltinSpec& spec) {
  spec.rejectUnused({"a", "b", "c", "n"});
  const double a = spec.getDouble("a", 1.0, 1e-6, 1e6);
  const double b = spec.getDouble("b", 0.7, 1e-6, 1e6);
  const double c = spec.getDouble("c", 0.45, 1e-6, 1e6);
  const int n = int(spec.getInt("n", 36, 1, 1024));
  // A positive scale of every axis keeps the geodesic sphere's outward orientation.
  TriMesh mesh = geodesicSphere(n);
  for (Vec3f& p : mesh.positions) p = Vec3f(float(a * p.x()), float(b * p.y()), float(c * p.z()));
  return mesh;
}

TriMesh makeCapsule(const BuiltinSpec& spec) {
  spec.rejectUnused({"r", "h", "n"});
  const double r = spec.getDouble("r", 0.5, 1e-6, 1e6);
  const double h = spec.getDouble("h", 1.0, 0.0, 1e6);
  const int n = int(spec.getInt("n", 64, 3, 8192));
  // A surface of revolution about z whose profile, by arclength s from the bottom pole, is a
  // quarter circle, a straight side of length h and a quarter circle; rows keep cells square.
  const double quarter = 0.5 * std::numbers::pi * r, length = 2 * quarter + h;
  const int rows = int(std::clamp<double>(std::lround(length / (2 * std::numbers::pi * r / n)), 2, 8192));
  TriMesh mesh = gridMesh(n, rows, true, false, [&](int i, int j) {
    const double u = 2 * std::numbers::pi * i / n, s = length * j / rows;
    double rho, z;
    if (s < quarter) {
      rho = r * std::sin(s / r), z = -0.5 * h - r * std::cos(s / r);
    } else if (s <= quarter + h) {
      rho = r, z = -0.5 * h + (s - quarter);
    } else {
      const double a = (s - quarter - h) / r;
      rho = r * std::cos(a), z = 0.5 * h + r * std::sin(a);
    }
    if (j == 0 || j == rows) rho = 0, z = (j == 0 ? -1 : 1) * (0.5 * h + r);  // one point per pole
    return Vec3d(rho * std::cos(u), rho * std::sin(u), z);
  });
  cleanMesh(mesh, CleanOptions{.weld = true, .dropUnused = true});  // poles: one vertex, no slivers
  return mesh;
}

}  // namespace kinvis::builtin
