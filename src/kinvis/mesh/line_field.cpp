// GCC 12 warns that an AVX-512 register may be used uninitialised inside Eigen's conjugate
// gradient (Eigen/src/Core/Redux.h through avx512fintrin.h): a false positive of its inliner.
// Silenced for this file alone, which is why it is compiled on its own (CMakeLists.txt).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "kinvis/mesh/line_field.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "kinvis/core/tangent_frame.hpp"

namespace kinvis {

LineField smoothLineField(const TriMesh& mesh, const VertexCurvature& curvature, float flat) {
  const int32_t nv = mesh.vertexCount();
  LineField field;
  field.tensor.assign(size_t(nv), {});
  field.weight.assign(size_t(nv), 0.f);
  if (nv == 0) return field;

  // Clamped cotangent weights (summed over the edge's triangles, then >= 0 so the fill obeys a
  // maximum principle), vertex areas, mean edge length.
  using Triplet = Eigen::Triplet<double>;
  std::vector<Triplet> cot;
  cot.reserve(mesh.triangles.size() * 6);
  std::vector<double> area(size_t(nv), 0.0);
  double edgeSum = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3d p[3] = {mesh.positions[t[0]].cast<double>(), mesh.positions[t[1]].cast<double>(),
                        mesh.positions[t[2]].cast<double>()};
    const double twiceArea = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    for (int k = 0; k < 3; ++k) {
      area[size_t(t[k])] += twiceArea / 6.0;
      edgeSum += (p[(k + 1) % 3] - p[k]).norm();
      if (!(twiceArea > 0)) continue;
      // The angle at k faces the edge (k+1, k+2).
      const Vec3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double c = 0.5 * a.dot(b) / twiceArea;
      const int32_t i = t[(k + 1) % 3], j = t[(k + 2) % 3];
      cot.emplace_back(std::min(i, j), std::max(i, j), c);
    }
  }
  const double h = edgeSum / double(3 * std::max<size_t>(mesh.triangles.size(), 1));
  const double length2 = 4 * h * h;  // l = 2 mean edges
  Eigen::SparseMatrix<double> w(nv, nv);
  w.setFromTriplets(cot.begin(), cot.end());
  std::vector<Triplet> entries;
  entries.reserve(size_t(w.nonZeros()) * 2 + size_t(nv));
  std::vector<double> diagonal(size_t(nv), 0.0);
  for (int k = 0; k < w.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(w, k); it; ++it) {
      const double e = length2 * std::max(0.0, it.value());
      if (e == 0) continue;
      entries.emplace_back(int(it.row()), int(it.col()), -e);
      entries.emplace_back(int(it.col()), int(it.row()), -e);
      diagonal[size_t(it.row())] += e;
      diagonal[size_t(it.col())] += e;
    }

  // Fidelity: the PCD confidence, plus a little everywhere so the system is definite (on a sphere,
  // where no direction is defined, the noise directions then cancel: coherence ~ 0).
  constexpr double kFloor = 1e-3;
  Eigen::MatrixXd rhs(nv, 7);
  for (int32_t v = 0; v < nv; ++v) {
    const double a1 = std::abs(curvature.k1[v]), a2 = std::abs(curvature.k2[v]);
    const double confidence = std::clamp((a1 - a2) / (a1 + a2 + flat), 0.0, 1.0);
    const double fidelity = area[size_t(v)] * (confidence + kFloor);
    diagonal[size_t(v)] += fidelity;
    const Vec3d& d1 = curvature.d1[v];
    const Vec3d& d2 = curvature.d2[v];
    const Mat3d q = 0.5 * (d1 * d1.transpose() - d2 * d2.transpose());
    const double c[7] = {q(0, 0), q(0, 1), q(0, 2), q(1, 1), q(1, 2), q(2, 2), 0.5};
    for (int k = 0; k < 7; ++k) rhs(v, k) = fidelity * (std::isfinite(c[k]) ? c[k] : 0.0);
  }
  for (int32_t v = 0; v < nv; ++v) entries.emplace_back(v, v, diagonal[size_t(v)]);
  Eigen::SparseMatrix<double> m(nv, nv);
  m.setFromTriplets(entries.begin(), entries.end());

  Eigen::MatrixXd x;
  constexpr int32_t kDirectLimit = 400000;  // vertices; beyond, CG keeps memory linear
  if (nv <= kDirectLimit) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
    if (solver.info() == Eigen::Success) x = solver.solve(rhs);
  }
  if (x.rows() != nv) {
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> solver(m);
    solver.setMaxIterations(2000);
    solver.setTolerance(1e-6);
    x = solver.solve(rhs);
  }
  for (int32_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 6; ++k) field.tensor[size_t(v)][k] = std::isfinite(x(v, k)) ? float(x(v, k)) : 0.f;
    field.weight[size_t(v)] = std::isfinite(x(v, 6)) ? float(x(v, 6)) : 0.f;
  }
  return field;
}

LineDirection lineDirection(const std::array<float, 6>& s, float weight, const Vec3f& n) {
  const Vec3f t1 = perpendicular(n);
  const Vec3f t2 = n.cross(t1);
  auto apply = [&](const Vec3f& v) {
    return Vec3f(s[0] * v.x() + s[1] * v.y() + s[2] * v.z(), s[1] * v.x() + s[3] * v.y() + s[4] * v.z(),
                 s[2] * v.x() + s[4] * v.y() + s[5] * v.z());
  };
  const Vec3f s1 = apply(t1), s2 = apply(t2);
  const float a = t1.dot(s1), b = t2.dot(s1), c = t2.dot(s2);
  const float half = 0.5f * (a - c), radius = std::sqrt(half * half + b * b);
  // The eigenvector of the larger eigenvalue (as in principalFrame), well conditioned.
  float vx = half >= 0 ? half + radius : b, vy = half >= 0 ? b : radius - half;
  const float len = std::sqrt(vx * vx + vy * vy);
  vx = len > 0 ? vx / len : 1.f, vy = len > 0 ? vy / len : 0.f;
  LineDirection out;
  out.direction = vx * t1 + vy * t2;
  out.coherence = weight > 0 ? std::clamp(radius / weight, 0.f, 1.f) : 0.f;
  return out;
}

}  // namespace kinvis
