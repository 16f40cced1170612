#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/surface_domain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinvis/core/error.hpp"
#include "kinvis/core/tangent_frame.hpp"

namespace kinvis {

namespace {
// How many particles ahead the particle loops fetch the face and vertex records they will read.
constexpr size_t kAhead = 8;
}  // namespace

SurfaceDomain::SurfaceDomain(TriMesh mesh) : mesh_(std::move(mesh)) {
  curvature_ = computeCurvature(mesh_);
  init();
}

SurfaceDomain::SurfaceDomain(TriMesh mesh, const VertexCurvature& curvature)
    : mesh_(std::move(mesh)), curvature_(curvature) {
  KINVIS_CHECK(curvature_.size() == mesh_.vertexCount(), "curvature arrays must be #V long");
  init();
}

void SurfaceDomain::init() {
  KINVIS_CHECK(mesh_.faceCount() > 0, "mesh has no triangles");
  topology_ = MeshTopology::build(mesh_);
  bounds_ = mesh_.bounds();
  area_ = mesh_.area();
  // Curvatures far below the shape's own scale are noise: treat them as flat (c_m -> 0).
  flatCurvature_ = 0.05f / std::max(bounds_.diagonal(), 1e-30f);
  const int32_t nf = mesh_.faceCount();
  static_assert(sizeof(FaceRecord) == 64, "a face record is one cache line");
  faces_.resize(nf);
  for (int32_t f = 0; f < nf; ++f) {
    const auto& t = mesh_.triangles[f];
    const Vec3d a = mesh_.positions[t[0]].cast<double>();
    const Vec3d e1 = mesh_.positions[t[1]].cast<double>() - a;
    const Vec3d e2 = mesh_.positions[t[2]].cast<double>() - a;
    const Vec3d c = e1.cross(e2);
    const double twiceArea = c.norm();
    const Vec3d n = twiceArea > 0 ? Vec3d(c / twiceArea) : Vec3d(0, 0, 1);
    // grad b1 = (e2 x n) / 2A and grad b2 = (n x e1) / 2A: b1 grows toward vertex 1, b2 toward 2.
    const double inv = twiceArea > 0 ? 1.0 / twiceArea : 0.0;
    FaceRecord& r = faces_[f];
    r.grad1 = (e2.cross(n) * inv).cast<float>();
    r.grad2 = (n.cross(e1) * inv).cast<float>();
    r.normal = n.cast<float>();
    r.vertex = t;
    r.across = topology_.across[f];
    r.acrossEdge = topology_.acrossEdge[f];
  }
  const int32_t nv = mesh_.vertexCount();
  vertices_.resize(nv);
  for (int32_t v = 0; v < nv; ++v) {
    // Second fundamental form as a 3x3 tensor in world coordinates: k1 d1 d1^T + k2 d2 d2^T.
    const Vec3d& d1 = curvature_.d1[v];
    const Vec3d& d2 = curvature_.d2[v];
    const Mat3d t = curvature_.k1[v] * d1 * d1.transpose() + curvature_.k2[v] * d2 * d2.transpose();
    vertices_[v].position = mesh_.positions[v];
    vertices_[v].normal = curvature_.normal[v].cast<float>();
    vertices_[v].tensor = {float(t(0, 0)), float(t(0, 1)), float(t(0, 2)),
                           float(t(1, 1)), float(t(1, 2)), float(t(2, 2))};
  }
}

Vec3f SurfaceDomain::pointOn(int32_t f, float u, float v) const {
  const auto& t = faces_[f].vertex;
  return (1 - u - v) * vertices_[t[0]].position + u * vertices_[t[1]].position + v * vertices_[t[2]].position;
}

std::vector<SpawnSite> SurfaceDomain::spawnSites(size_t count, uint64_t seed) const {
  const int32_t nf = mesh_.faceCount();
  std::vector<double> cumulative(nf);
  double sum = 0;
  for (int32_t f = 0; f < nf; ++f) cumulative[f] = (sum += mesh_.faceArea(f));
  std::vector<SpawnSite> sites(count);
#pragma omp parallel for schedule(static) if (count >= kParallelMin)
  for (size_t k = 0; k < count; ++k) {
    Rng rng(seed, k, 0x5173);
    const double target = rng.uniformDouble() * sum;
    const int32_t f = int32_t(std::min<ptrdiff_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin(), nf - 1));
    // Uniform point in a triangle: fold the unit square onto it.
    float a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    sites[k] = {pointOn(f, a, b), f, a, b};
  }
  return sites;
}

void SurfaceDomain::place(ParticleSet& particles, size_t i, const SpawnSite& site, Rng& rng) const {
  const int32_t f = site.face;
  particles.face[i] = f;
  particles.u[i] = site.u;
  particles.v[i] = site.v;
  particles.iso[i] = 0;
  particles.setPosition(i, pointOn(f, site.u, site.v));
  const auto& t = mesh_.triangles[f];
  const Vec3f t1 = (mesh_.positions[t[1]] - mesh_.positions[t[0]]).normalized();
  const Vec3f t2 = faces_[f].normal.cross(t1);
  const float angle = rng.uniform() * 2 * std::numbers::pi_v<float>;
  particles.setDirection(i, std::cos(angle) * t1 + std::sin(angle) * t2);
}

const LineField& SurfaceDomain::lineField() const {
  std::call_once(lineFieldOnce_, [&] { lineField_ = smoothLineField(mesh_, curvature_, flatCurvature_); });
  return lineField_;
}

void SurfaceDomain::sampleFrames(const ParticleSet& p, LocalFrames& frames) const {
  const size_t n = p.size();
  frames.resize(n);
  const LineField* field = frames.wantGuide ? &lineField() : nullptr;
  // In batches, as the volume domain does: the interpolation (gathers from three vertex records)
  // first, then the frame solve over the batch as one vectorised loop.
  constexpr size_t kBatch = 128;
  const size_t batches = (n + kBatch - 1) / kBatch;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t b = 0; b < batches; ++b) {
    const size_t i0 = b * kBatch, count = std::min(kBatch, n - i0);
    float nrm[3][kBatch], ten[6][kBatch], fn[3][kBatch];
    for (size_t k = 0; k < count; ++k) {
      const size_t i = i0 + k;
      // Records a few particles ahead are fetched early: on a large mesh they are rarely in cache.
      if (i + 2 * kAhead < n) __builtin_prefetch(&faces_[p.face[i + 2 * kAhead]]);
      if (i + kAhead < n)
        for (int32_t v : faces_[p.face[i + kAhead]].vertex) __builtin_prefetch(&vertices_[v]);
      const FaceRecord& face = faces_[p.face[i]];
      const float w[3] = {1 - p.u[i] - p.v[i], p.u[i], p.v[i]};
      Vec3f normal = Vec3f::Zero();
      std::array<float, 6> s{};
      for (int c = 0; c < 3; ++c) {
        const VertexRecord& vr = vertices_[face.vertex[c]];
        normal += w[c] * vr.normal;
        for (int e = 0; e < 6; ++e) s[e] += w[c] * vr.tensor[e];
      }
      for (int a = 0; a < 3; ++a) nrm[a][k] = normal[a], fn[a][k] = face.normal[a];
      for (int e = 0; e < 6; ++e) ten[e][k] = s[e];
    }
#pragma GCC ivdep
    for (size_t k = 0; k < count; ++k) {
      const float len = std::sqrt(nrm[0][k] * nrm[0][k] + nrm[1][k] * nrm[1][k] + nrm[2][k] * nrm[2][k]);
      const bool ok = len > 1e-12f;
      const float inv = ok ? 1.f / len : 0.f;
      const Vec3f normal(ok ? nrm[0][k] * inv : fn[0][k], ok ? nrm[1][k] * inv : fn[1][k],
                         ok ? nrm[2][k] * inv : fn[2][k]);
      const PrincipalFrame pf =
          principalFrame({ten[0][k], ten[1][k], ten[2][k], ten[3][k], ten[4][k], ten[5][k]}, normal, flatCurvature_);
      const size_t i = i0 + k;
      frames.nx[i] = normal.x(), frames.ny[i] = normal.y(), frames.nz[i] = normal.z();
      frames.cx[i] = pf.d1.x(), frames.cy[i] = pf.d1.y(), frames.cz[i] = pf.d1.z();
      frames.k1[i] = pf.k1, frames.k2[i] = pf.k2;
      frames.anisotropy[i] = pf.anisotropy;
      frames.gradientMagnitude[i] = 1.f;
    }
    if (!field) continue;
    for (size_t k = 0; k < count; ++k) {  // the filling line field, interpolated as the tensor is
      const size_t i = i0 + k;
      const FaceRecord& face = faces_[p.face[i]];
      const float w[3] = {1 - p.u[i] - p.v[i], p.u[i], p.v[i]};
      std::array<float, 6> x{};
      float weight = 0;
      for (int c = 0; c < 3; ++c) {
        for (int e = 0; e < 6; ++e) x[e] += w[c] * field->tensor[face.vertex[c]][e];
        weight += w[c] * field->weight[face.vertex[c]];
      }
      const LineDirection g = lineDirection(x, weight, frames.normal(i));
      frames.gx[i] = g.direction.x(), frames.gy[i] = g.direction.y(), frames.gz[i] = g.direction.z();
      frames.guide[i] = g.coherence;
    }
  }
}

SurfaceWalk SurfaceDomain::walk(int32_t f, float u, float v, Vec3f d, float distance) const {
  SurfaceWalk result{f, u, v, d};
  float b[3] = {1 - u - v, u, v};
  float remaining = distance;
  constexpr int kMaxCrossings = 256;
  for (int iter = 0; iter < kMaxCrossings && remaining > 0; ++iter) {
    const FaceRecord& F = faces_[f];
    for (int32_t g : F.across)  // the next face is one of these: its record is on the way meanwhile
      if (g >= 0) __builtin_prefetch(&faces_[g]);
    const Vec3f g1 = F.grad1, g2 = F.grad2;
    const Vec3f g0 = -g1 - g2;
    const float db[3] = {g0.dot(d), g1.dot(d), g2.dot(d)};
    float t = remaining;
    int exit = -1;
    for (int k = 0; k < 3; ++k)
      if (db[k] < 0) {
        const float tk = std::max(0.f, -b[k] / db[k]);
        if (tk < t) t = tk, exit = k;
      }
    for (int k = 0; k < 3; ++k) b[k] = std::max(0.f, b[k] + t * db[k]);
    remaining -= t;
    if (exit < 0) break;
    b[exit] = 0;
    const Vec3f inward = (exit == 0 ? g0 : exit == 1 ? g1 : g2).normalized();
    const int edge = (exit + 1) % 3;  // edge from vertex `edge` to vertex `edge+1`, opposite `exit`
    const int32_t g = F.across[edge];
    if (g < 0) {
      // Boundary or non-manifold edge: reflect inside the plane of f (Sec. IV-A keeps particles on).
      d -= 2 * d.dot(inward) * inward;
      result.hitBoundary = true;
      continue;
    }
    const FaceRecord& G = faces_[g];
    const int32_t va = F.vertex[edge], vb = F.vertex[(edge + 1) % 3];
    // The edge's direction from va to vb, from f's own record: inward (into f, across the edge)
    // turned a quarter about the normal, without reading the vertices.
    const Vec3f along = inward.cross(F.normal).normalized();
    // Unfold: keep the component along the shared edge, turn the across-edge component from
    // "out of f" to "into g".
    const int eg = F.acrossEdge[edge];
    const int oppositeG = (eg + 2) % 3;
    const Vec3f gradOpp = oppositeG == 0 ? Vec3f(-G.grad1 - G.grad2) : oppositeG == 1 ? G.grad1 : G.grad2;
    const Vec3f intoG = gradOpp.normalized();
    const float a = d.dot(along), across = std::max(0.f, -d.dot(inward));
    d = a * along + across * intoG;
    const float wa = b[edge], wb = b[(edge + 1) % 3];
    float nb[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      if (G.vertex[k] == va) nb[k] = wa;
      if (G.vertex[k] == vb) nb[k] = wb;
    }
    b[0] = nb[0], b[1] = nb[1], b[2] = nb[2];
    f = g;
    ++result.edgesCrossed;
  }
  // Keep the direction exactly tangent to the final face and unit length.
  const Vec3f n = faces_[f].normal;
  d -= d.dot(n) * n;
  const float len = d.norm();
  if (len > 1e-20f) d /= len;
  else {
    const auto& t = mesh_.triangles[f];
    d = (mesh_.positions[t[1]] - mesh_.positions[t[0]]).normalized();
  }
  const float sum = b[0] + b[1] + b[2];
  result.face = f;
  result.u = b[1] / sum;
  result.v = b[2] / sum;
  result.direction = d;
  return result;
}

void SurfaceDomain::advance(ParticleSet& p, float distance) const {
  // On a large mesh the face and vertex records a particle reads are rarely in cache. In batches:
  // every walk of the batch first (the start faces of particles a few places ahead are fetched
  // early, and each final face's corners as soon as it is known), then the positions, whose corner
  // reads no longer wait behind the next walk.
  const size_t n = p.size();
  constexpr size_t kBatch = 64;
  const size_t batches = (n + kBatch - 1) / kBatch;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (size_t b = 0; b < batches; ++b) {
    const size_t i0 = b * kBatch, i1 = std::min(n, i0 + kBatch);
    for (size_t i = i0; i < i1; ++i) {
      if (i + kAhead < n) __builtin_prefetch(&faces_[p.face[i + kAhead]]);
      Vec3f d = p.direction(i);
      const Vec3f fn = faces_[p.face[i]].normal;
      d -= d.dot(fn) * fn;  // the rules' directions are tangent to the smooth normal: use the face's
      const SurfaceWalk w = walk(p.face[i], p.u[i], p.v[i], d.normalized(), distance);
      for (int32_t v : faces_[w.face].vertex) __builtin_prefetch(&vertices_[v].position);
      p.face[i] = w.face;
      p.u[i] = w.u;
      p.v[i] = w.v;
      p.setDirection(i, w.direction);
    }
    for (size_t i = i0; i < i1; ++i) p.setPosition(i, pointOn(p.face[i], p.u[i], p.v[i]));
  }
}

double SurfaceDomain::surfaceDistance(const ParticleSet& p, size_t i) const {
  // Distance from the particle to its own triangle: an upper bound of the distance to the mesh.
  const auto& t = mesh_.triangles[p.face[i]];
  const Vec3d q = p.position(i).cast<double>();
  const Vec3d a = mesh_.positions[t[0]].cast<double>(), b = mesh_.positions[t[1]].cast<double>(),
              c = mesh_.positions[t[2]].cast<double>();
  const Vec3d n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn <= 0) return (q - a).norm();
  const Vec3d proj = q - (q - a).dot(n) / nn * n;
  const double w1 = (proj - a).cross(c - a).dot(n) / nn;  // weight of b
  const double w2 = (b - a).cross(proj - a).dot(n) / nn;
  if (w1 >= 0 && w2 >= 0 && w1 + w2 <= 1) return std::abs((q - a).dot(n)) / std::sqrt(nn);
  auto segment = [&](const Vec3d& s0, const Vec3d& s1) {
    const Vec3d e = s1 - s0;
    const double h = std::clamp((q - s0).dot(e) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
    return (q - s0 - h * e).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

}  // namespace kinvis
