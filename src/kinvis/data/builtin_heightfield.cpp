// The user-study height field (Sec. VII): random Gaussian peaks and valleys over a square, the
// tallest peak and the deepest valley at least twice as high / deep as every other one.
#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_mesh_parts.hpp"

namespace kinvis {

namespace {
const std::vector<std::string> kKeys = {"size", "n", "seed", "peaks", "valleys", "height"};
}  // namespace

double HeightfieldInfo::heightAt(double x, double y) const {
  double z = 0;
  for (const HeightfieldBump& b : bumps) {
    const double dx = x - b.center.x(), dy = y - b.center.y();
    z += b.height * std::exp(-(dx * dx + dy * dy) / (2.0 * double(b.sigma) * b.sigma));
  }
  return z;
}

void HeightfieldInfo::localExtrema(int n, std::vector<Vec3d>& maxima, std::vector<Vec3d>& minima) const {
  maxima.clear();
  minima.clear();
  std::vector<double> z(size_t(n + 1) * size_t(n + 1));
  auto at = [&](int i, int j) -> double& { return z[size_t(j) * size_t(n + 1) + size_t(i)]; };
  auto coord = [&](int i) { return size * (double(i) / n - 0.5); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) at(i, j) = heightAt(coord(i), coord(j));
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      bool isMax = true, isMin = true;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          if (di || dj) {
            isMax = isMax && at(i, j) > at(i + di, j + dj);
            isMin = isMin && at(i, j) < at(i + di, j + dj);
          }
      if (isMax) maxima.emplace_back(coord(i), coord(j), at(i, j));
      if (isMin) minima.emplace_back(coord(i), coord(j), at(i, j));
    }
}

HeightfieldInfo makeHeightfieldInfo(const BuiltinSpec& spec) {
  if (spec.name != "heightfield")
    throw InputError(spec.text, "", "expected builtin:heightfield");
  spec.rejectUnused(kKeys);
  const double size = spec.getDouble("size", 2.0, 1e-6, 1e6);
  const uint64_t seed = spec.getUint("seed", 1);
  const int peaks = int(spec.getInt("peaks", 3, 1, 16));
  const int valleys = int(spec.getInt("valleys", 3, 1, 16));
  const double height = spec.getDouble("height", 0.25, 1e-6, 1e6);

  // Order: tallest peak, deepest valley, then the smaller ones. Others are at most 0.45 of the
  // main one; centres are at least 2.2 (s_i + s_j) apart so tails change heights by < 0.2%.
  std::vector<double> heights = {height, -height * (0.8 + 0.2 * Rng(seed, 1, 0x4e11).uniformDouble())};
  Rng rng(seed, 2, 0x4e11);
  for (int k = 1; k < peaks; ++k) heights.push_back(height * (0.15 + 0.3 * rng.uniformDouble()));
  for (int k = 1; k < valleys; ++k) heights.push_back(heights[1] * (0.15 + 0.3 * rng.uniformDouble()));

  HeightfieldInfo info;
  info.size = float(size);
  for (size_t k = 0; k < heights.size(); ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < 20000 && !placed; ++attempt) {
      const double sigma = size * (0.05 + 0.03 * rng.uniformDouble());
      const double half = 0.5 * size - 2.0 * sigma;  // keep the border close to z = 0
      const Vec2f c(float(half * (2 * rng.uniformDouble() - 1)),
                    float(half * (2 * rng.uniformDouble() - 1)));
      bool clear = true;
      for (const HeightfieldBump& b : info.bumps)
        clear = clear && (c - b.center).norm() >= 2.2 * (sigma + b.sigma);
      if (!clear) continue;
      info.bumps.push_back({c, float(sigma), float(heights[k])});
      placed = true;
    }
    if (!placed)
      throw InputError(spec.text, "parameter peaks",
                       "cannot place " + std::to_string(heights.size()) +
                           " separated bumps; expected fewer peaks and valleys");
  }
  return info;
}

namespace builtin {

TriMesh makeHeightfield(const BuiltinSpec& spec) {
  const HeightfieldInfo info = makeHeightfieldInfo(spec);
  const int n = int(spec.getInt("n", 128, 2, 8192));
  const double size = info.size;
  return gridMesh(n, n, false, false, [&](int i, int j) {
    const double x = size * (double(i) / n - 0.5), y = size * (double(j) / n - 0.5);
    return Vec3d(x, y, info.heightAt(x, y));
  });
}

}  // namespace builtin

}  // namespace kinvis
