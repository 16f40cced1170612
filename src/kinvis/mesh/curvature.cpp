// computeCurvature: dispatch to the estimator, plus the pieces every estimator shares
// (vertex rings, vertex normals, tangent frames, sorting of principal values).
#include "kinvis/mesh/curvature.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "kinvis/core/error.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/mesh/curvature_internal.hpp"

namespace kinvis {
namespace curvature_detail {

VertexRings buildOneRing(const TriMesh& mesh) {
  const int32_t nv = mesh.vertexCount();
  VertexRings rings;
  rings.offset.assign(size_t(nv) + 1, 0);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      KINVIS_CHECK(t[i] >= 0 && t[i] < nv, "triangle index out of range");
      rings.offset[size_t(t[i]) + 1] += 2;
    }
  for (int32_t v = 0; v < nv; ++v) rings.offset[v + 1] += rings.offset[v];
  std::vector<int32_t> fill(rings.offset.begin(), rings.offset.end() - 1);
  rings.index.resize(size_t(rings.offset[nv]));
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      rings.index[fill[t[i]]++] = t[(i + 1) % 3];
      rings.index[fill[t[i]]++] = t[(i + 2) % 3];
    }
  // Sort and deduplicate each row, dropping v itself (repeated-index triangles), then compact.
  int32_t write = 0;
  for (int32_t v = 0; v < nv; ++v) {
    const auto begin = rings.index.begin() + rings.offset[v];
    const auto end = rings.index.begin() + rings.offset[v + 1];
    std::sort(begin, end);
    const int32_t start = write;
    int32_t last = -1;
    for (auto it = begin; it != end; ++it)
      if (*it != last && *it != v) rings.index[write++] = last = *it;
      else last = *it;
    rings.offset[v] = start;
  }
  rings.offset[nv] = write;
  rings.index.resize(size_t(write));
  rings.index.shrink_to_fit();
  return rings;
}

std::vector<Vec3d> areaWeightedNormals(const TriMesh& mesh) {
  std::vector<Vec3d> normals(mesh.positions.size(), Vec3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Vec3d p0 = mesh.positions[t[0]].cast<double>();
    const Vec3d n = (mesh.positions[t[1]].cast<double>() - p0)
                        .cross(mesh.positions[t[2]].cast<double>() - p0);  // 2 x area
    for (int i = 0; i < 3; ++i) normals[t[i]] += n;
  }
  for (Vec3d& n : normals) {
    const double len = n.norm();
    n = len > 0 && std::isfinite(len) ? Vec3d(n / len) : Vec3d(0, 0, 1);
  }
  return normals;
}

void tangentFrame(const Vec3d& n, Vec3d& t1, Vec3d& t2) {
  // Cross with the axis least aligned with n, so the result is never near zero.
  const Vec3d a = std::abs(n.x()) < 0.6 ? Vec3d(1, 0, 0)
                  : std::abs(n.y()) < 0.6 ? Vec3d(0, 1, 0) : Vec3d(0, 0, 1);
  t1 = a.cross(n).normalized();
  t2 = n.cross(t1);
}

void storePrincipal(VertexCurvature& out, int32_t v, const Vec3d& n, const Vec3d& e1,
                    const Vec3d& e2, double a, double b, double c) {
  if (!(std::isfinite(a) && std::isfinite(b) && std::isfinite(c))) a = b = c = 0;
  const double mean = 0.5 * (a + c);
  const double half = std::hypot(0.5 * (a - c), b);
  const double theta = 0.5 * std::atan2(2 * b, a - c);  // direction of the larger eigenvalue
  Vec3d dmax = std::cos(theta) * e1 + std::sin(theta) * e2;
  double kmax = mean + half, kmin = mean - half;
  if (std::abs(kmin) > std::abs(kmax)) {
    std::swap(kmax, kmin);
    dmax = n.cross(dmax);
  }
  out.normal[v] = n;
  out.k1[v] = kmax;
  out.k2[v] = kmin;
  out.d1[v] = dmax.normalized();
  out.d2[v] = n.cross(out.d1[v]);
}

void resizeCurvature(VertexCurvature& out, int32_t vertexCount) {
  const size_t n = size_t(vertexCount);
  out.normal.resize(n);
  out.d1.resize(n);
  out.d2.resize(n);
  out.k1.resize(n);
  out.k2.resize(n);
}

}  // namespace curvature_detail

VertexCurvature computeCurvature(const TriMesh& mesh, const CurvatureOptions& options) {
  if (options.rings < 1 || options.rings > 2)
    throw InputError("curvature", "rings", "expected 1 or 2, got " + std::to_string(options.rings));
  if (options.degree < 2 || options.degree > 3)
    throw InputError("curvature", "degree",
                     "expected 2 or 3, got " + std::to_string(options.degree));
  if (options.normalIterations < 0 || options.normalIterations > 3)
    throw InputError("curvature", "normal iterations",
                     "expected 0..3, got " + std::to_string(options.normalIterations));
  VertexCurvature out;
  curvature_detail::resizeCurvature(out, mesh.vertexCount());
  const int threads = options.threads > 0 ? options.threads : threadCount();
  switch (options.method) {
    case CurvatureMethod::HeightFit:
      curvature_detail::heightFitCurvature(mesh, options, threads, out);
      break;
    case CurvatureMethod::FaceTensor:
      curvature_detail::faceTensorCurvature(mesh, out);
      break;
  }
  return out;
}

}  // namespace kinvis
