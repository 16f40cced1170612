#include "kinvis/data/builtin_volumes.hpp"

#include <algorithm>
#include <cmath>

#include "kinvis/core/error.hpp"
#include "kinvis/core/rng.hpp"

namespace kinvis {
namespace {

ScalarVolume cube(const std::function<double(const Vec3d&)>& field, int n, const std::string& source) {
  const double h = 2.0 / (n - 1);
  return sampleVolume(field, Vec3i(n, n, n), Vec3d(h, h, h), Vec3d(-1, -1, -1), source);
}

/// Scales values to [0, 1] (the classic 8-bit data sets are used this way).
void normalize(ScalarVolume& v) {
  const auto [lo, hi] = v.valueRange();
  const float s = hi > lo ? 1.0f / (hi - lo) : 1.0f;
  for (float& x : v.values) x = (x - lo) * s;
}

ScalarVolume orbital(const BuiltinSpec& spec) {
  spec.rejectUnused({"n"});
  const int n = int(spec.getInt("n", 64, 8, 512));
  // A 3d-like orbital: radial r^2 e^{-r/a} times a mix of d(x^2-y^2) and d(z^2) angular parts,
  // squared (probability); four equatorial lobes, two polar lobes and a ring.
  ScalarVolume v = cube(
      [](const Vec3d& p) {
        const double x = p.x(), y = p.y(), z = p.z(), r2 = p.squaredNorm(), r = std::sqrt(r2);
        const double psi = ((x * x - y * y) + 0.55 * (2 * z * z - x * x - y * y)) * std::exp(-r / 0.17);
        return psi * psi;
      },
      n, spec.text);
  normalize(v);
  // The probability is peaked; a square root spreads the lobes' levels like a density volume.
  for (float& x : v.values) x = std::sqrt(x);
  v.suggestedIso = 0.3;
  return v;
}

ScalarVolume jet(const BuiltinSpec& spec) {
  spec.rejectUnused({"n", "seed"});
  const int n = int(spec.getInt("n", 64, 8, 512));
  const uint64_t seed = spec.getUint("seed", 1);
  Rng rng(seed, 0, 7);
  double phase[4];
  for (double& ph : phase) ph = 6.283185307179586 * rng.uniformDouble();
  const double h = 2.0 / (n - 1);
  const int nz = (3 * n) / 2;
  ScalarVolume v = sampleVolume(
      [&](const Vec3d& p) {
        const double z = p.z();
        // Plume from a nozzle at z = 0 that widens and meanders, with azimuthal ripples.
        const double cx = 0.12 * std::sin(2.1 * z + phase[0]), cy = 0.1 * std::sin(1.7 * z + phase[1]);
        const double dx = p.x() - cx, dy = p.y() - cy, rho2 = dx * dx + dy * dy;
        const double w = 0.06 + 0.22 * z;
        const double ripple = 1 + 0.18 * std::sin(9 * z + 4 * std::atan2(dy, dx) + phase[2]) +
                              0.1 * std::sin(17 * z + phase[3]);
        return std::exp(-rho2 / (2 * w * w) * ripple) / (1 + 0.9 * z) * (1 - std::exp(-z * 12));
      },
      Vec3i(n, n, nz), Vec3d(h, h, h), Vec3d(-1, -1, 0), spec.text);
  normalize(v);
  v.suggestedIso = 0.25;
  return v;
}

ScalarVolume blobs(const BuiltinSpec& spec) {
  spec.rejectUnused({"n", "count", "seed"});
  const int n = int(spec.getInt("n", 64, 8, 512));
  const int count = int(spec.getInt("count", 8, 1, 64));
  const uint64_t seed = spec.getUint("seed", 1);
  struct Blob { Vec3d c; double s, a; };
  std::vector<Blob> bs;
  for (int b = 0; b < count; ++b) {
    Rng rng(seed, uint64_t(b), 11);
    Blob blob;
    for (int a = 0; a < 3; ++a) blob.c[a] = -0.55 + 1.1 * rng.uniformDouble();
    blob.s = 0.12 + 0.16 * rng.uniformDouble();
    blob.a = 0.5 + 0.5 * rng.uniformDouble();
    bs.push_back(blob);
  }
  ScalarVolume v = cube(
      [&](const Vec3d& p) {
        double f = 0;
        for (const Blob& b : bs) f += b.a * std::exp(-(p - b.c).squaredNorm() / (2 * b.s * b.s));
        return f;
      },
      n, spec.text);
  normalize(v);
  v.suggestedIso = 0.5;
  return v;
}

ScalarVolume sphereField(const BuiltinSpec& spec) {
  spec.rejectUnused({"n", "R"});
  const int n = int(spec.getInt("n", 64, 8, 512));
  const double R = spec.getDouble("R", 0.6, 0.05, 0.95);
  ScalarVolume v = cube([](const Vec3d& p) { return p.norm(); }, n, spec.text);
  v.suggestedIso = R;
  return v;
}

ScalarVolume torusField(const BuiltinSpec& spec) {
  spec.rejectUnused({"n", "R", "r"});
  const int n = int(spec.getInt("n", 64, 8, 512));
  const double R = spec.getDouble("R", 0.55, 0.05, 0.95);
  const double r = spec.getDouble("r", 0.25, 0.01, 0.9);
  if (!(r < R) || R + r > 0.98)
    throw InputError(spec.text, "r", "expected r < R and R + r <= 0.98 (the torus must fit in [-1, 1]^3)");
  ScalarVolume v = cube(
      [R](const Vec3d& p) {
        const double rho = std::hypot(p.x(), p.y());
        return std::hypot(rho - R, p.z());
      },
      n, spec.text);
  v.suggestedIso = r;
  return v;
}

ScalarVolume capsuleField(const BuiltinSpec& spec) {
  spec.rejectUnused({"n", "r", "l"});
  const int n = int(spec.getInt("n", 64, 8, 512));
  const double r = spec.getDouble("r", 0.35, 0.01, 0.9);
  const double l = spec.getDouble("l", 0.4, 0, 0.9);
  if (r + l > 0.98) throw InputError(spec.text, "l", "expected r + l <= 0.98 (the capsule must fit in [-1, 1]^3)");
  ScalarVolume v = cube(
      [l](const Vec3d& p) { return std::hypot(std::hypot(p.x(), p.y()), std::max(std::abs(p.z()) - l, 0.0)); }, n,
      spec.text);
  v.suggestedIso = r;
  return v;
}

}  // namespace

const std::vector<std::string>& builtinVolumeNames() {
  static const std::vector<std::string> names{"orbital", "jet", "blobs", "sphere-field", "torus-field", "capsule-field"};
  return names;
}

bool isBuiltinVolumeName(const std::string& name) {
  const auto& names = builtinVolumeNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

ScalarVolume makeBuiltinVolume(const BuiltinSpec& spec) {
  ScalarVolume v;
  if (spec.name == "orbital") v = orbital(spec);
  else if (spec.name == "jet") v = jet(spec);
  else if (spec.name == "blobs") v = blobs(spec);
  else if (spec.name == "sphere-field") v = sphereField(spec);
  else if (spec.name == "torus-field") v = torusField(spec);
  else if (spec.name == "capsule-field") v = capsuleField(spec);
  else {
    std::string list;
    for (const auto& n : builtinVolumeNames()) list += (list.empty() ? "" : ", ") + n;
    throw InputError(spec.text, "", "unknown builtin volume '" + spec.name + "', expected one of " + list);
  }
  v.storedType = "float32";
  v.validate();
  return v;
}

ScalarVolume sampleVolume(const std::function<double(const Vec3d&)>& field, const Vec3i& dims,
                          const Vec3d& spacing, const Vec3d& origin, const std::string& source) {
  ScalarVolume v;
  v.dims = dims;
  v.spacing = spacing;
  v.origin = origin;
  v.source = source;
  v.values.resize(v.voxelCount());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i)
        v.values[v.linear(i, j, k)] = float(field(v.worldFromIndex(Vec3d(i, j, k))));
  return v;
}

}  // namespace kinvis
