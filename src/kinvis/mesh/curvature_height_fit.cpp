// CurvatureMethod::HeightFit: for each vertex, a weighted least-squares fit of a height function
// z = f(x, y) over its k-ring, in a tangent frame of the vertex normal, through the vertex itself.
// f is a quadric (5 unknowns) or a cubic (9: the cubic terms absorb the bias that one-sided,
// irregular neighbourhoods give a quadric). The shape operator of the fitted graph is taken exactly
// (first fundamental form included), so the slope of the fit also refines the normal. Each vertex
// is independent: parallel over vertices, same result on any thread count.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "kinvis/mesh/curvature_internal.hpp"

namespace kinvis::curvature_detail {
namespace {

constexpr int kMaxUnknowns = 9;

/// Monomials of the height function at scaled (x, y): quadric first, then cubic terms.
inline void monomials(double x, double y, double* m) {
  m[0] = x * x;
  m[1] = x * y;
  m[2] = y * y;
  m[3] = x;
  m[4] = y;
  m[5] = x * x * x;
  m[6] = x * x * y;
  m[7] = x * y * y;
  m[8] = y * y * y;
}

/// Weighted least squares with N unknowns by normal equations and Cholesky (coordinates are
/// scaled to the neighbourhood size, so the system is well conditioned in double). Writes the
/// first five coefficients; false if the points do not determine the fit.
template <int N>
bool fitHeight(const double* x, const double* y, const double* z, const double* w, int count,
               double* coef) {
  double a[N][N] = {};
  double r[N] = {};
  for (int i = 0; i < count; ++i) {
    double m[kMaxUnknowns];
    monomials(x[i], y[i], m);
    for (int j = 0; j < N; ++j) {
      const double wm = w[i] * m[j];
      r[j] += wm * z[i];
      for (int k = 0; k <= j; ++k) a[j][k] += wm * m[k];
    }
  }
  // In-place Cholesky a = L L^T (lower triangle); a pivot that loses almost all of its diagonal
  // means the neighbourhood does not determine that coefficient.
  for (int j = 0; j < N; ++j) {
    double d = a[j][j];
    for (int k = 0; k < j; ++k) d -= a[j][k] * a[j][k];
    if (!(d > 1e-9 * a[j][j]) || !(a[j][j] > 0)) return false;
    const double l = std::sqrt(d);
    a[j][j] = l;
    const double inv = 1.0 / l;
    for (int i = j + 1; i < N; ++i) {
      double s = a[i][j];
      for (int k = 0; k < j; ++k) s -= a[i][k] * a[j][k];
      a[i][j] = s * inv;
    }
  }
  for (int j = 0; j < N; ++j) {
    double s = r[j];
    for (int k = 0; k < j; ++k) s -= a[j][k] * r[k];
    r[j] = s / a[j][j];
  }
  for (int j = N - 1; j >= 0; --j) {
    double s = r[j];
    for (int k = j + 1; k < N; ++k) s -= a[k][j] * r[k];
    r[j] = s / a[j][j];
  }
  for (int j = 0; j < 5; ++j) coef[j] = r[j];
  return true;
}

/// Umbilic fallback for tiny neighbourhoods: z = a (x^2 + y^2) only.
bool fitUmbilic(const double* x, const double* y, const double* z, const double* w, int count,
                double* coef) {
  double num = 0, den = 0;
  for (int i = 0; i < count; ++i) {
    const double q = x[i] * x[i] + y[i] * y[i];
    num += w[i] * q * z[i];
    den += w[i] * q * q;
  }
  if (!(den > 0)) return false;
  coef[0] = coef[2] = num / den;
  coef[1] = coef[3] = coef[4] = 0;
  return true;
}

/// Scratch space of one thread.
struct Workspace {
  std::vector<int32_t> stamp;  ///< last vertex whose neighbourhood included each vertex
  std::vector<int32_t> hood;   ///< neighbourhood of the current vertex
  std::vector<double> x, y, z, w;
};

/// Collects the k-ring of v (without v) into ws.hood.
void gatherRing(const VertexRings& rings, int32_t v, int ringCount, Workspace& ws) {
  ws.hood.clear();
  ws.stamp[v] = v;
  for (int32_t i = rings.offset[v]; i < rings.offset[v + 1]; ++i) {
    const int32_t q = rings.index[i];
    ws.stamp[q] = v;
    ws.hood.push_back(q);
  }
  if (ringCount < 2) return;
  const size_t first = ws.hood.size();
  for (size_t i = 0; i < first; ++i) {
    const int32_t q = ws.hood[i];
    for (int32_t j = rings.offset[q]; j < rings.offset[q + 1]; ++j) {
      const int32_t s = rings.index[j];
      if (ws.stamp[s] == v) continue;
      ws.stamp[s] = v;
      ws.hood.push_back(s);
    }
  }
}

}  // namespace

void heightFitCurvature(const TriMesh& mesh, const CurvatureOptions& options, int threads,
                        VertexCurvature& out) {
  const int32_t nv = mesh.vertexCount();
  const VertexRings rings = buildOneRing(mesh);
  const std::vector<Vec3d> normals = areaWeightedNormals(mesh);

#pragma omp parallel num_threads(threads)
  {
    Workspace ws;
    ws.stamp.assign(size_t(nv), -1);
#pragma omp for schedule(static, 1024)
    for (int32_t v = 0; v < nv; ++v) {
      const Vec3d p = mesh.positions[v].cast<double>();
      Vec3d n = normals[v];
      Vec3d t1, t2;
      tangentFrame(n, t1, t2);
      gatherRing(rings, v, options.rings, ws);
      const int count = int(ws.hood.size());
      ws.x.resize(size_t(count));
      ws.y.resize(size_t(count));
      ws.z.resize(size_t(count));
      ws.w.resize(size_t(count));
      double h2 = 0;
      for (int i = 0; i < count; ++i) h2 += (mesh.positions[ws.hood[i]].cast<double>() - p).squaredNorm();
      const double h = count > 0 ? std::sqrt(h2 / count) : 0.0;
      double coef[5] = {0, 0, 0, 0, 0};
      bool fitted = false;
      for (int pass = 0; h > 0 && pass <= options.normalIterations; ++pass) {
        const double inv = 1.0 / h;
        for (int i = 0; i < count; ++i) {
          const Vec3d d = (mesh.positions[ws.hood[i]].cast<double>() - p) * inv;
          ws.x[i] = d.dot(t1);
          ws.y[i] = d.dot(t2);
          ws.z[i] = d.dot(n);
          ws.w[i] = 1.0 / (0.25 + d.squaredNorm());
        }
        fitted = (options.degree >= 3 && count >= 12 &&
                  fitHeight<9>(ws.x.data(), ws.y.data(), ws.z.data(), ws.w.data(), count, coef)) ||
                 (count >= 5 &&
                  fitHeight<5>(ws.x.data(), ws.y.data(), ws.z.data(), ws.w.data(), count, coef)) ||
                 fitUmbilic(ws.x.data(), ws.y.data(), ws.z.data(), ws.w.data(), count, coef);
        if (!fitted) break;
        if (pass < options.normalIterations) {
          // Refit in the frame of the fitted normal.
          n = (n - coef[3] * t1 - coef[4] * t2).normalized();
          tangentFrame(n, t1, t2);
        }
      }
      if (!fitted) {
        storePrincipal(out, v, n, t1, t2, 0, 0, 0);
        continue;
      }
      // Shape operator of the graph (x, y, f) at the vertex, in an orthonormal tangent basis.
      const double fx = coef[3], fy = coef[4];
      const double fxx = 2 * coef[0] / h, fxy = coef[1] / h, fyy = 2 * coef[2] / h;
      const Vec3d xu = t1 + fx * n, xv = t2 + fy * n;
      const Vec3d nn = xu.cross(xv).normalized();
      const double wlen = std::sqrt(1 + fx * fx + fy * fy);
      const Vec3d e1 = xu.normalized();
      const Vec3d e2 = nn.cross(e1);
      // J maps (u, v) coordinates to (e1, e2) coordinates; S = J^-T L J^-1 with L = -II, so that
      // surfaces bending away from the normal (convex for outward normals) are positive.
      const double j00 = xu.norm(), j01 = xv.dot(e1), j11 = xv.dot(e2);
      const double m00 = 1 / j00, m01 = -j01 / (j00 * j11), m11 = 1 / j11;
      const double l00 = -fxx / wlen, l01 = -fxy / wlen, l11 = -fyy / wlen;
      const double s00 = m00 * m00 * l00;
      const double s01 = m00 * (m01 * l00 + m11 * l01);
      const double s11 = m01 * m01 * l00 + 2 * m01 * m11 * l01 + m11 * m11 * l11;
      storePrincipal(out, v, nn, e1, e2, s00, s01, s11);
    }
  }
}

}  // namespace kinvis::curvature_detail
