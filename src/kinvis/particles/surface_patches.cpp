// Surface neighbours (Sec. IV-G): particles closer in space than the interaction radius interact
// only if the surface connects them nearby, so the two sides of a thin sheet or two parallel
// sheets never flock or repel each other. The mesh is cut into patches about two radii across; two patches "touch" when a chain of adjacent patches joins them inside a ball of a few
// radii. Particles carry their patch as the label; within a grid block whose labels all touch,
// the neighbour kernel needs no per-pair test at all.
#include <algorithm>

#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/surface_domain.hpp"

namespace kinvis {
namespace {

class SurfacePatches final : public Sheets {
 public:
  SurfacePatches(const TriMesh& mesh, const MeshTopology& topology, const Box3& bounds, float radius);

  void label(const ParticleSet& particles, std::vector<uint32_t>& labels) const override {
    const size_t n = particles.size();
    labels.resize(n);
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (size_t i = 0; i < n; ++i) labels[i] = facePatch_[particles.face[i]];
  }

  bool touch(uint32_t a, uint32_t b) const override {
    if (a == b) return true;
    const auto& t = patchTouches_[a];
    return std::binary_search(t.begin(), t.end(), b);
  }

 private:
  std::vector<uint32_t> facePatch_;
  std::vector<std::vector<uint32_t>> patchTouches_;  // sorted
};

SurfacePatches::SurfacePatches(const TriMesh& mesh, const MeshTopology& topology, const Box3& bounds,
                               float radius) {
  const int32_t nf = mesh.faceCount();
  std::vector<Vec3f> centroid(nf);
  for (int32_t f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles[f];
    centroid[f] = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.f;
  }

  // Patches: the connected pieces of the surface inside each cell of a grid of edge 2 x radius
  // (compact, no slivers, deterministic), so a particle's neighbourhood spans few patches.
  const float patchCell = 2 * radius;
  const Vec3f origin = bounds.lo;
  auto cellKey = [&](const Vec3f& q) {
    const Vec3f c = (q - origin) / patchCell;
    return (uint64_t(std::max(0.f, c.x())) & 0x1fffff) | ((uint64_t(std::max(0.f, c.y())) & 0x1fffff) << 21) |
           ((uint64_t(std::max(0.f, c.z())) & 0x1fffff) << 42);
  };
  std::vector<uint64_t> faceKey(nf);
  for (int32_t f = 0; f < nf; ++f) faceKey[f] = cellKey(centroid[f]);
  constexpr uint32_t kNone = ~0u;
  facePatch_.assign(nf, kNone);
  std::vector<Vec3f> center;
  std::vector<float> extent;
  std::vector<int32_t> queue;
  for (int32_t seed = 0; seed < nf; ++seed) {
    if (facePatch_[seed] != kNone) continue;
    const uint32_t p = uint32_t(center.size());
    facePatch_[seed] = p;
    queue.assign(1, seed);
    Vec3f sum = Vec3f::Zero();
    for (size_t q = 0; q < queue.size(); ++q) {
      const int32_t f = queue[q];
      sum += centroid[f];
      for (int32_t g : topology.across[f])
        if (g >= 0 && facePatch_[g] == kNone && faceKey[g] == faceKey[seed]) {
          facePatch_[g] = p;
          queue.push_back(g);
        }
    }
    const Vec3f c = sum / float(queue.size());
    float ext = 0;
    for (int32_t f : queue)
      for (int32_t v : mesh.triangles[f]) ext = std::max(ext, (mesh.positions[v] - c).norm());
    center.push_back(c);
    extent.push_back(ext);
  }

  // Patch graph from edge adjacency.
  const size_t np = center.size();
  std::vector<std::vector<uint32_t>> adjacent(np);
  for (int32_t f = 0; f < nf; ++f)
    for (int32_t g : topology.across[f])
      if (g >= 0 && facePatch_[g] != facePatch_[f]) adjacent[facePatch_[f]].push_back(facePatch_[g]);
  for (auto& a : adjacent) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }

  // Patches reachable from P through patches that stay within the ball around P's centre.
  patchTouches_.assign(np, {});
  std::vector<uint32_t> mark(np, kNone), frontier;
#pragma omp parallel for schedule(dynamic, 64) firstprivate(mark, frontier)
  for (size_t p = 0; p < np; ++p) {
    std::vector<uint32_t> reach{uint32_t(p)};
    mark[p] = uint32_t(p);
    frontier.assign(1, uint32_t(p));
    while (!frontier.empty()) {
      const uint32_t q = frontier.back();
      frontier.pop_back();
      for (uint32_t r : adjacent[q]) {
        if (mark[r] == p) continue;
        if ((center[r] - center[p]).norm() > extent[p] + extent[r] + 2 * radius) continue;
        mark[r] = uint32_t(p);
        reach.push_back(r);
        frontier.push_back(r);
      }
    }
    std::sort(reach.begin(), reach.end());
    patchTouches_[p] = std::move(reach);
  }
  // Make the relation symmetric.
  std::vector<std::vector<uint32_t>> extra(np);
  for (size_t p = 0; p < np; ++p)
    for (uint32_t q : patchTouches_[p])
      if (!std::binary_search(patchTouches_[q].begin(), patchTouches_[q].end(), uint32_t(p)))
        extra[q].push_back(uint32_t(p));
  for (size_t p = 0; p < np; ++p)
    if (!extra[p].empty()) {
      auto& t = patchTouches_[p];
      t.insert(t.end(), extra[p].begin(), extra[p].end());
      std::sort(t.begin(), t.end());
      t.erase(std::unique(t.begin(), t.end()), t.end());
    }
}

}  // namespace

std::shared_ptr<const Sheets> SurfaceDomain::sheets(float radius) const {
  return std::make_shared<SurfacePatches>(mesh_, topology_, bounds_, radius);
}

}  // namespace kinvis
