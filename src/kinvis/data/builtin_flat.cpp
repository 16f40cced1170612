// Open builtin shapes whose boundaries are mesh boundaries: cylinder, plane, two sheets.
#include <cmath>
#include <numbers>

#include "kinvis/data/builtin_mesh_parts.hpp"

namespace kinvis::builtin {

namespace {
// Square of side `size` at height z, n x n cells, normal +z.
TriMesh square(double size, int n, double z) {
  return gridMesh(n, n, false, false, [&](int i, int j) {
    return Vec3d(size * (double(i) / n - 0.5), size * (double(j) / n - 0.5), z);
  });
}
}  // namespace

TriMesh makeCylinder(const BuiltinSpec& spec) {
  spec.rejectUnused({"r", "h", "n"});
  const double r = spec.getDouble("r", 0.5, 1e-6, 1e6);
  const double h = spec.getDouble("h", 2.0, 1e-6, 1e6);
  const int n = int(spec.getInt("n", 64, 3, 8192));
  // Rows so cells are roughly square; capped to keep a thin, long tube within memory.
  const double cell = 2 * std::numbers::pi * r / n;
  const int rows = int(std::clamp<double>(std::lround(h / cell), 1, 8192));
  return gridMesh(n, rows, true, false, [&](int i, int j) {
    const double u = 2 * std::numbers::pi * i / n;
    return Vec3d(r * std::cos(u), r * std::sin(u), h * (double(j) / rows - 0.5));
  });
}

TriMesh makePlane(const BuiltinSpec& spec) {
  spec.rejectUnused({"size", "n"});
  const double size = spec.getDouble("size", 2.0, 1e-6, 1e6);
  const int n = int(spec.getInt("n", 64, 1, 8192));
  return square(size, n, 0.0);
}

TriMesh makeSheets(const BuiltinSpec& spec) {
  spec.rejectUnused({"size", "gap", "n"});
  const double size = spec.getDouble("size", 2.0, 1e-6, 1e6);
  const double gap = spec.getDouble("gap", 0.5, 1e-6, 1e6);
  const int n = int(spec.getInt("n", 32, 1, 8192));
  TriMesh mesh = square(size, n, -0.5 * gap);
  const TriMesh top = square(size, n, 0.5 * gap);
  const int32_t base = mesh.vertexCount();
  mesh.positions.insert(mesh.positions.end(), top.positions.begin(), top.positions.end());
  for (auto t : top.triangles) mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return mesh;
}

}  // namespace kinvis::builtin
