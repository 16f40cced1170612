// computeCurvature: dispatch to the estimator, plus the pieces every estimator shares
// (vertex rings, vertex normals, tangent frames, sorting of principal values).
#include "kinvis/mesh/curvature.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "kinvis/core/error.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/mesh/curvature_internal.hpp"

namespace kinvis {
namespace curvature_detail {

void adviseHugePages(void* data, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr uintptr_t kPage = 4096;
  if (bytes < (uintptr_t(4) << 20)) return;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + kPage - 1) & ~(kPage - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(kPage - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

VertexRings buildOneRing(const TriMesh& mesh) {
  const int32_t nv = mesh.vertexCount();
  VertexRings rings;
  resizeLarge(rings.offset, size_t(nv) + 1);
  std::fill(rings.offset.begin(), rings.offset.end(), 0);
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      KINVIS_CHECK(t[i] >= 0 && t[i] < nv, "triangle index out of range");
      rings.offset[size_t(t[i]) + 1] += 2;
    }
  for (int32_t v = 0; v < nv; ++v) rings.offset[v + 1] += rings.offset[v];
  std::vector<int32_t> fill;
  resizeLarge(fill, size_t(nv));
  std::copy(rings.offset.begin(), rings.offset.end() - 1, fill.begin());
  resizeLarge(rings.index, size_t(rings.offset[nv]));
  for (const auto& t : mesh.triangles)
    for (int i = 0; i < 3; ++i) {
      rings.index[fill[t[i]]++] = t[(i + 1) % 3];
      rings.index[fill[t[i]]++] = t[(i + 2) % 3];
    }
  // Sort and deduplicate each row (insertion sort: rows are ~12 long), dropping v itself
  // (repeated-index triangles), then compact in place.
  int32_t write = 0;
  for (int32_t v = 0; v < nv; ++v) {
    int32_t* row = rings.index.data() + rings.offset[v];
    const int32_t len = rings.offset[v + 1] - rings.offset[v];
    for (int32_t i = 1; i < len; ++i) {
      const int32_t key = row[i];
      int32_t j = i - 1;
      for (; j >= 0 && row[j] > key; --j) row[j + 1] = row[j];
      row[j + 1] = key;
    }
    const int32_t start = write;
    for (int32_t i = 0; i < len; ++i)
      if (row[i] != v && (i == 0 || row[i] != row[i - 1])) rings.index[write++] = row[i];
    rings.offset[v] = start;
  }
  rings.offset[nv] = write;
  rings.index.resize(size_t(write));
  return rings;
}

namespace {
/// Sums weight(corner) * face normal into each vertex, then normalises.
template <class Weight>
std::vector<Vec3d> weightedNormals(const TriMesh& mesh, Weight weight) {
  std::vector<Vec3d> normals;
  resizeLarge(normals, mesh.positions.size());
  std::fill(normals.begin(), normals.end(), Vec3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Vec3d p0 = mesh.positions[t[0]].cast<double>();
    const Vec3d p1 = mesh.positions[t[1]].cast<double>();
    const Vec3d p2 = mesh.positions[t[2]].cast<double>();
    const Vec3d n = (p1 - p0).cross(p2 - p0);  // 2 x area
    const double l0 = (p2 - p1).squaredNorm(), l1 = (p0 - p2).squaredNorm(),
                 l2 = (p1 - p0).squaredNorm();
    normals[t[0]] += weight(l2, l1) * n;  // the two edges at corner 0 are opposite 2 and 1
    normals[t[1]] += weight(l0, l2) * n;
    normals[t[2]] += weight(l1, l0) * n;
  }
  for (Vec3d& n : normals) {
    const double len = n.norm();
    n = len > 0 && std::isfinite(len) ? Vec3d(n / len) : Vec3d(0, 0, 1);
  }
  return normals;
}
}  // namespace

std::vector<Vec3d> areaWeightedNormals(const TriMesh& mesh) {
  return weightedNormals(mesh, [](double, double) { return 1.0; });
}

std::vector<Vec3d> maxWeightedNormals(const TriMesh& mesh) {
  return weightedNormals(mesh, [](double a, double b) { return a > 0 && b > 0 ? 1 / (a * b) : 0.0; });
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
  const double half = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  double kmax = mean + half, kmin = mean - half;
  // Eigenvector of kmax from the better-conditioned row of (S - kmax I).
  double ex = b, ey = kmax - a;
  if (a > c) {
    ex = kmax - c;
    ey = b;
  }
  if (ex == 0 && ey == 0) ex = 1;  // umbilic: any direction
  Vec3d dmax = ex * e1 + ey * e2;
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
  resizeLarge(out.normal, n);
  resizeLarge(out.d1, n);
  resizeLarge(out.d2, n);
  resizeLarge(out.k1, n);
  resizeLarge(out.k2, n);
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
