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

/// Exponents (of x, of y) of the height-function monomials: quadric first, then cubic terms.
constexpr int kExpX[9] = {2, 1, 0, 1, 0, 3, 2, 1, 0};
constexpr int kExpY[9] = {0, 1, 2, 0, 1, 0, 1, 2, 3};

/// Weighted least squares z ~ sum_j c_j x^ax_j y^ay_j (+ c_N z^2 when ZZ) with N polynomial
/// unknowns, by normal equations and LDL^T. The z^2 regressor turns the graph into an implicit
/// quadric-like model that is exact on circles and spheres (x^2 + z^2 = 2 r z): it absorbs the
/// quartic truncation term k^3 x^4 / 8 that otherwise biases k by ~(edge / radius)^2, and leaves
/// the derivatives at the vertex unchanged (z^2 is of fourth order there). The polynomial block
/// of the normal matrix comes from the moments sum w x^a y^b (2 <= a+b <= 2*degree), each a dot
/// product over the points (vectorises). Coordinates are scaled to the neighbourhood size, so the
/// system is well conditioned in double. px/py are scratch of 7*count doubles. Writes the first
/// five coefficients; false if the points do not determine the fit.
template <int N, bool ZZ>
bool fitHeight(const double* x, const double* y, const double* z, const double* w, int count,
               double* px, double* py, double* coef) {
  constexpr int kPow = N > 5 ? 7 : 5;  // powers 0 .. 2*degree
  constexpr int M = N + (ZZ ? 1 : 0);
  // px[k*count + i] = w_i x_i^k, py[k*count + i] = y_i^k.
  for (int i = 0; i < count; ++i) {
    px[i] = w[i];
    py[i] = 1;
  }
  for (int k = 1; k < kPow; ++k)
    for (int i = 0; i < count; ++i) {
      px[k * count + i] = px[(k - 1) * count + i] * x[i];
      py[k * count + i] = py[(k - 1) * count + i] * y[i];
    }
  double mom[kPow][kPow] = {};
  for (int a = 0; a < kPow; ++a)
    for (int b = 0; a + b < kPow; ++b) {
      if (a + b < 2) continue;
      const double* pa = px + a * count;
      const double* pb = py + b * count;
      double s = 0;
      for (int i = 0; i < count; ++i) s += pa[i] * pb[i];
      mom[a][b] = s;
    }
  double m[M][M];
  double r[M];
  for (int j = 0; j < N; ++j) {
    const double* pa = px + kExpX[j] * count;
    const double* pb = py + kExpY[j] * count;
    double s = 0, sz = 0;
    for (int i = 0; i < count; ++i) {
      const double t = pa[i] * pb[i] * z[i];
      s += t;
      sz += t * z[i];
    }
    r[j] = s;
    if constexpr (ZZ) m[N][j] = sz;
  }
  if constexpr (ZZ) {
    double s3 = 0, s4 = 0;
    for (int i = 0; i < count; ++i) {
      const double z3 = w[i] * z[i] * z[i] * z[i];
      s3 += z3;
      s4 += z3 * z[i];
    }
    r[N] = s3;
    m[N][N] = s4;
  }
  for (int j = 0; j < N; ++j)
    for (int k = 0; k <= j; ++k) m[j][k] = mom[kExpX[j] + kExpX[k]][kExpY[j] + kExpY[k]];
  // In-place LDL^T (unit lower L below the diagonal, D kept as reciprocals); a pivot that loses
  // almost all of its diagonal means the neighbourhood does not determine that coefficient.
  // The z^2 unknown comes last, so when it is undetermined (a flat neighbourhood has z = 0) the
  // polynomial block's factors stand and it is simply left out.
  double dinv[M];
  int used = M;
  for (int j = 0; j < M; ++j) {
    double d = m[j][j];
    for (int k = 0; k < j; ++k) d -= m[j][k] * m[j][k] * m[k][k];
    if (!(m[j][j] > 0) || !(d > 1e-9 * m[j][j])) {
      if (j < N) return false;
      used = N;
      break;
    }
    m[j][j] = d;
    dinv[j] = 1.0 / d;
    for (int i = j + 1; i < M; ++i) {
      double s = m[i][j];
      for (int k = 0; k < j; ++k) s -= m[i][k] * m[j][k] * m[k][k];
      m[i][j] = s * dinv[j];
    }
  }
  for (int j = 0; j < used; ++j)
    for (int k = 0; k < j; ++k) r[j] -= m[j][k] * r[k];
  for (int j = 0; j < used; ++j) r[j] *= dinv[j];
  for (int j = used - 1; j >= 0; --j)
    for (int k = j + 1; k < used; ++k) r[j] -= m[k][j] * r[k];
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
  std::vector<Vec3d> d;         ///< neighbour minus vertex, world units
  std::vector<double> x, y, z, w;
  std::vector<double> px, py;   ///< powers for fitHeight
};

/// Collects the k-ring of v (without v) into ws.hood[0 .. count-1]; returns count.
int gatherRing(const VertexRings& rings, int32_t v, int ringCount, Workspace& ws) {
  const int32_t* index = rings.index.data();
  const int32_t* offset = rings.offset.data();
  size_t bound = size_t(offset[v + 1] - offset[v]);
  if (ringCount >= 2)
    for (int32_t i = offset[v]; i < offset[v + 1]; ++i)
      bound += size_t(offset[index[i] + 1] - offset[index[i]]);
  if (ws.hood.size() < bound) ws.hood.resize(2 * bound);
  int32_t* hood = ws.hood.data();
  int32_t* stamp = ws.stamp.data();
  stamp[v] = v;
  int count = 0;
  for (int32_t i = offset[v]; i < offset[v + 1]; ++i) {
    stamp[index[i]] = v;
    hood[count++] = index[i];
  }
  if (ringCount < 2) return count;
  const int first = count;
  for (int i = 0; i < first; ++i) {
    const int32_t q = hood[i];
    for (int32_t j = offset[q]; j < offset[q + 1]; ++j) {  // branch-free: keep s if not seen
      const int32_t s = index[j];
      hood[count] = s;
      count += stamp[s] != v;
      stamp[s] = v;
    }
  }
  return count;
}

/// Fits the richest model the neighbourhood determines: cubic, then quadric, then umbilic; the
/// circle term only with the cubic (a quadric leaves odd terms it would alias) and where there
/// are at least 1.6 times as many points as unknowns.
bool fitNeighbourhood(Workspace& ws, int count, const CurvatureOptions& options, double* coef) {
  const double *x = ws.x.data(), *y = ws.y.data(), *z = ws.z.data(), *w = ws.w.data();
  double *px = ws.px.data(), *py = ws.py.data();
  const bool zz = options.circleTerm;
  if (options.degree >= 3) {
    if (zz && count >= 16 && fitHeight<9, true>(x, y, z, w, count, px, py, coef)) return true;
    if (count >= 12 && fitHeight<9, false>(x, y, z, w, count, px, py, coef)) return true;
  }
  if (count >= 5 && fitHeight<5, false>(x, y, z, w, count, px, py, coef)) return true;
  return fitUmbilic(x, y, z, w, count, coef);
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
    resizeLarge(ws.stamp, size_t(nv));
    std::fill(ws.stamp.begin(), ws.stamp.end(), -1);
#pragma omp for schedule(static, 1024)
    for (int32_t v = 0; v < nv; ++v) {
      const Vec3d p = mesh.positions[v].cast<double>();
      Vec3d n = normals[v];
      Vec3d t1, t2;
      tangentFrame(n, t1, t2);
      const int count = gatherRing(rings, v, options.rings, ws);
      if (ws.d.size() < size_t(count)) {
        ws.d.resize(size_t(count));
        ws.x.resize(size_t(count));
        ws.y.resize(size_t(count));
        ws.z.resize(size_t(count));
        ws.w.resize(size_t(count));
        ws.px.resize(7 * size_t(count));
        ws.py.resize(7 * size_t(count));
      }
      double h2 = 0;
      for (int i = 0; i < count; ++i) {
        ws.d[i] = mesh.positions[ws.hood[i]].cast<double>() - p;
        h2 += ws.d[i].squaredNorm();
      }
      const double h = count > 0 ? std::sqrt(h2 / count) : 0.0;  // RMS neighbour distance
      double coef[5] = {0, 0, 0, 0, 0};
      bool fitted = false;
      for (int pass = 0; h > 0 && pass <= options.normalIterations; ++pass) {
        const double inv = 1.0 / h;
        const Vec3d s1 = t1 * inv, s2 = t2 * inv, sn = n * inv;
        for (int i = 0; i < count; ++i) {
          const Vec3d& d = ws.d[i];
          ws.x[i] = d.dot(s1);
          ws.y[i] = d.dot(s2);
          ws.z[i] = d.dot(sn);
          // Nearer points weigh more: the fit's truncation error grows with distance.
          ws.w[i] = 1.0 / (0.25 + ws.x[i] * ws.x[i] + ws.y[i] * ws.y[i] + ws.z[i] * ws.z[i]);
        }
        fitted = fitNeighbourhood(ws, count, options, coef);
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
