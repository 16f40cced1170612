// Rusinkiewicz 2004, "Estimating curvatures and their derivatives on triangle meshes": per face,
// fit the second fundamental form to the change of vertex normals along the three edges; give
// each vertex the Voronoi-area-weighted average of its faces' tensors, rotated into its frame.
// The 3x3 least-squares system is solved with a complete, pivot-checked LDL^T in double (the
// published solver reads entries it never assigned; see /work/shared/ANCHORS.md).
#include <array>
#include <cmath>

#include "kinvis/mesh/curvature_internal.hpp"

namespace kinvis::curvature_detail {
namespace {

/// Voronoi corner areas of a triangle (Meyer et al. 2003, obtuse triangles split by halves).
std::array<double, 3> cornerAreas(const std::array<Vec3d, 3>& e, double area) {
  const std::array<double, 3> l2{e[0].squaredNorm(), e[1].squaredNorm(), e[2].squaredNorm()};
  const std::array<double, 3> ew{l2[0] * (l2[1] + l2[2] - l2[0]), l2[1] * (l2[2] + l2[0] - l2[1]),
                                 l2[2] * (l2[0] + l2[1] - l2[2])};
  std::array<double, 3> c{};
  for (int i = 0; i < 3; ++i) {
    if (ew[i] > 0) continue;
    const int j = (i + 1) % 3, k = (i + 2) % 3;  // vertex i is obtuse: it gets half the area
    c[j] = -0.25 * l2[k] * area / e[i].dot(e[k]);
    c[k] = -0.25 * l2[j] * area / e[i].dot(e[j]);
    c[i] = area - c[j] - c[k];
    return c;
  }
  const double scale = 0.5 * area / (ew[0] + ew[1] + ew[2]);
  for (int i = 0; i < 3; ++i) c[i] = scale * (ew[(i + 1) % 3] + ew[(i + 2) % 3]);
  return c;
}

/// Solves the symmetric 3x3 system m x = r by LDL^T; false if a pivot is not positive.
bool solveSymmetric3(const Mat3d& m, const Vec3d& r, Vec3d& x) {
  const double scale = m.diagonal().cwiseAbs().maxCoeff();
  const double tiny = 1e-12 * scale;
  const double d0 = m(0, 0);
  if (!(d0 > tiny)) return false;
  const double l10 = m(1, 0) / d0, l20 = m(2, 0) / d0;
  const double d1 = m(1, 1) - l10 * l10 * d0;
  if (!(d1 > tiny)) return false;
  const double l21 = (m(2, 1) - l20 * l10 * d0) / d1;
  const double d2 = m(2, 2) - l20 * l20 * d0 - l21 * l21 * d1;
  if (!(d2 > tiny)) return false;
  const double y0 = r[0], y1 = r[1] - l10 * y0, y2 = r[2] - l20 * y0 - l21 * y1;
  x[2] = y2 / d2;
  x[1] = y1 / d1 - l21 * x[2];
  x[0] = y0 / d0 - l10 * x[1] - l20 * x[2];
  return true;
}

/// Rotates the frame (u, v) about u x v so that its normal becomes unit normal n.
void rotateFrame(Vec3d& u, Vec3d& v, const Vec3d& n) {
  const Vec3d old = u.cross(v);
  const double ndot = old.dot(n);
  if (ndot <= -1.0) {
    u = -u;
    v = -v;
    return;
  }
  const Vec3d perp = n - ndot * old;
  const Vec3d dperp = (old + n) / (1 + ndot);
  u -= dperp * u.dot(perp);
  v -= dperp * v.dot(perp);
}

}  // namespace

void faceTensorCurvature(const TriMesh& mesh, VertexCurvature& out) {
  const int32_t nv = mesh.vertexCount();
  const std::vector<Vec3d> normals = maxWeightedNormals(mesh);
  std::vector<Vec3d> frameU(static_cast<size_t>(nv)), frameV(static_cast<size_t>(nv));
  for (int32_t v = 0; v < nv; ++v) tangentFrame(normals[v], frameU[v], frameV[v]);
  std::vector<Vec3d> tensor(size_t(nv), Vec3d::Zero());  // (kuu, kuv, kvv) in the vertex frame
  std::vector<double> weight(size_t(nv), 0.0);

  // Serial scatter over faces: one deterministic pass, a small part of the total cost.
  for (const auto& f : mesh.triangles) {
    std::array<Vec3d, 3> p;
    for (int i = 0; i < 3; ++i) p[i] = mesh.positions[f[i]].cast<double>();
    const std::array<Vec3d, 3> e{p[2] - p[1], p[0] - p[2], p[1] - p[0]};  // e[i] opposite i
    const Vec3d n2 = e[0].cross(e[1]);
    const double area = 0.5 * n2.norm();
    if (!(area > 0)) continue;
    const Vec3d t = e[0].normalized();
    const Vec3d n = n2.normalized();
    const Vec3d b = n.cross(t);
    Mat3d m = Mat3d::Zero();
    Vec3d r = Vec3d::Zero();
    for (int j = 0; j < 3; ++j) {
      const double u = e[j].dot(t), v = e[j].dot(b);
      const Vec3d dn = normals[f[(j + 2) % 3]] - normals[f[(j + 1) % 3]];
      const double dnu = dn.dot(t), dnv = dn.dot(b);
      m(0, 0) += u * u;
      m(0, 1) += u * v;
      m(2, 2) += v * v;
      r[0] += dnu * u;
      r[1] += dnu * v + dnv * u;
      r[2] += dnv * v;
    }
    m(1, 1) = m(0, 0) + m(2, 2);
    m(1, 2) = m(0, 1);
    m(1, 0) = m(0, 1);
    m(2, 1) = m(1, 2);
    Vec3d k;
    if (!solveSymmetric3(m, r, k)) continue;
    const std::array<double, 3> corner = cornerAreas(e, area);
    for (int j = 0; j < 3; ++j) {
      const int32_t vj = f[j];
      // Express the face tensor in the vertex frame, rotated into the face plane.
      Vec3d u = frameU[vj], v = frameV[vj];
      rotateFrame(u, v, n);
      const double u1 = u.dot(t), v1 = u.dot(b), u2 = v.dot(t), v2 = v.dot(b);
      tensor[vj] += corner[j] * Vec3d(k[0] * u1 * u1 + k[1] * 2 * u1 * v1 + k[2] * v1 * v1,
                                      k[0] * u1 * u2 + k[1] * (u1 * v2 + u2 * v1) + k[2] * v1 * v2,
                                      k[0] * u2 * u2 + k[1] * 2 * u2 * v2 + k[2] * v2 * v2);
      weight[vj] += corner[j];
    }
  }
  for (int32_t v = 0; v < nv; ++v) {
    const Vec3d k = weight[v] > 0 ? Vec3d(tensor[v] / weight[v]) : Vec3d::Zero();
    storePrincipal(out, v, normals[v], frameU[v], frameV[v], k[0], k[1], k[2]);
  }
}

}  // namespace kinvis::curvature_detail
