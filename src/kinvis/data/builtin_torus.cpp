// Torus around the z axis with exact curvature, optionally irregularly triangulated: vertices are
// moved inside the (u, v) parameter domain and evaluated exactly, so they stay on the surface.
#include <cmath>
#include <numbers>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_mesh_parts.hpp"

namespace kinvis {

namespace {
// Torus point at parameters u (around z) and v (around the tube), radians.
Vec3d torusPoint(double R, double r, double u, double v) {
  return {(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)};
}
}  // namespace

namespace builtin {

TriMesh makeTorus(const BuiltinSpec& spec) {
  spec.rejectUnused({"R", "r", "n", "jitter", "seed"});
  const double R = spec.getDouble("R", 1.0, 1e-6, 1e6);
  const double r = spec.getDouble("r", 0.4, 1e-6, 1e6);
  if (!(r < R)) throw InputError(spec.text, "parameter r", "expected r < R (a ring torus)");
  const int nu = int(spec.getInt("n", 96, 3, 8192));
  const double jitter = spec.getDouble("jitter", 0.0, 0.0, 1.0);
  const uint64_t seed = spec.getUint("seed", 1);
  const int nv = std::max(3, int(std::lround(nu * r / R)));

  // Corner offsets below a quarter cell keep every quad convex in (u, v), so either diagonal
  // gives unfolded triangles (0.35 was measured to fold some).
  const double reach = 0.2 * jitter;
  const double du = 2 * std::numbers::pi / nu, dv = 2 * std::numbers::pi / nv;
  auto pos = [&](int i, int j) {
    double oi = 0, oj = 0;
    if (reach > 0) {
      Rng rng(seed, uint64_t(j) * uint64_t(nu) + uint64_t(i), 0x7041);
      oi = reach * (2 * rng.uniformDouble() - 1);
      oj = reach * (2 * rng.uniformDouble() - 1);
    }
    return torusPoint(R, r, (i + oi) * du, (j + oj) * dv);
  };
  auto flip = [&](int i, int j) {
    if (reach <= 0) return false;
    return (Rng(seed, uint64_t(j) * uint64_t(nu) + uint64_t(i), 0xd1a6).next() & 1) != 0;
  };
  return gridMesh(nu, nv, true, true, pos, flip);
}

}  // namespace builtin

TorusCurvature torusCurvatureAt(const Vec3d& p, double R, double r) {
  const double u = std::atan2(p.y(), p.x());
  const double rho = std::hypot(p.x(), p.y());
  const double v = std::atan2(p.z(), rho - R);
  const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
  TorusCurvature c;
  c.normal = Vec3d(cv * cu, cv * su, sv);
  const Vec3d meridian(-sv * cu, -sv * su, cv);  // along the tube circle
  const Vec3d parallel(-su, cu, 0);              // around the z axis
  const double kMeridian = 1.0 / r, kParallel = cv / (R + r * cv);
  if (std::abs(kMeridian) >= std::abs(kParallel)) {
    c.k1 = kMeridian, c.dir1 = meridian, c.k2 = kParallel, c.dir2 = parallel;
  } else {
    c.k1 = kParallel, c.dir1 = parallel, c.k2 = kMeridian, c.dir2 = meridian;
  }
  return c;
}

double torusDistance(const Vec3d& p, double R, double r) {
  return std::abs(std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r);
}

}  // namespace kinvis
