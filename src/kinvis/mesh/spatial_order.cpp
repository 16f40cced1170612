#include "kinvis/mesh/spatial_order.hpp"

#include <algorithm>
#include <numeric>

namespace kinvis {

namespace {

/// Spreads the low 21 bits of x to every third bit.
uint64_t spread3(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

bool lexLess(const Vec3f& a, const Vec3f& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

}  // namespace

uint64_t mortonKey(const Vec3f& p, const Box3& box) {
  // In double, so no box of finite floats overflows (a side of 6e38) or sinks to a scale of
  // infinity (a side of 1e-39, fuzz_mesh_stl); a position outside the box, or NaN, keys as 0.
  double side = 0;
  for (int a = 0; a < 3; ++a) side = std::max(side, double(box.hi[a]) - double(box.lo[a]));
  uint64_t key = 0;
  if (!(side > 0)) return key;
  constexpr double top = (1 << 21) - 1;
  for (int a = 0; a < 3; ++a) {
    const double t = (double(p[a]) - double(box.lo[a])) / side * top;
    key |= spread3(t > 0 ? uint64_t(std::min(t, top)) : 0) << a;
  }
  return key;
}

MeshPermutation reorderSpatially(TriMesh& mesh) {
  const size_t nf = mesh.triangles.size(), nv = mesh.positions.size();
  const bool hasUvs = mesh.cornerUvs.size() == nf && nf > 0;
  // Canonical rotation of each face: corner 0 at the smallest position, cyclic order kept.
  for (size_t f = 0; f < nf; ++f) {
    auto& t = mesh.triangles[f];
    int first = 0;
    for (int k = 1; k < 3; ++k)
      if (lexLess(mesh.positions[t[k]], mesh.positions[t[first]])) first = k;
    if (first == 0) continue;
    std::rotate(t.begin(), t.begin() + first, t.end());
    if (hasUvs) std::rotate(mesh.cornerUvs[f].begin(), mesh.cornerUvs[f].begin() + first, mesh.cornerUvs[f].end());
  }
  const Box3 box = mesh.bounds();
  std::vector<uint64_t> key(nf);
  for (size_t f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles[f];
    // Each corner divided first: a sum of three coordinates near the float limit overflows.
    key[f] = mortonKey(mesh.positions[t[0]] / 3.f + mesh.positions[t[1]] / 3.f + mesh.positions[t[2]] / 3.f, box);
  }
  MeshPermutation perm;
  perm.oldFace.resize(nf);
  std::iota(perm.oldFace.begin(), perm.oldFace.end(), 0);
  std::stable_sort(perm.oldFace.begin(), perm.oldFace.end(), [&](int32_t a, int32_t b) {
    if (key[a] != key[b]) return key[a] < key[b];
    for (int k = 0; k < 3; ++k) {
      const Vec3f& pa = mesh.positions[mesh.triangles[a][k]];
      const Vec3f& pb = mesh.positions[mesh.triangles[b][k]];
      if (pa != pb) return lexLess(pa, pb);
    }
    return false;
  });

  perm.newVertex.assign(nv, -1);
  std::vector<Vec3f> positions;
  positions.reserve(nv);
  std::vector<std::array<int32_t, 3>> triangles(nf);
  std::vector<std::array<Vec2f, 3>> uvs(hasUvs ? nf : 0);
  for (size_t f = 0; f < nf; ++f) {
    const int32_t old = perm.oldFace[f];
    for (int k = 0; k < 3; ++k) {
      const int32_t v = mesh.triangles[old][k];
      if (perm.newVertex[v] < 0) {
        perm.newVertex[v] = int32_t(positions.size());
        positions.push_back(mesh.positions[v]);
      }
      triangles[f][k] = perm.newVertex[v];
    }
    if (hasUvs) uvs[f] = mesh.cornerUvs[old];
  }
  for (size_t v = 0; v < nv; ++v)
    if (perm.newVertex[v] < 0) {
      perm.newVertex[v] = int32_t(positions.size());
      positions.push_back(mesh.positions[v]);
    }
  if (mesh.vertexOfFileVertex.empty()) {
    mesh.vertexOfFileVertex = perm.newVertex;
  } else {
    for (int32_t& v : mesh.vertexOfFileVertex)
      if (v >= 0) v = perm.newVertex[v];
  }
  mesh.positions = std::move(positions);
  mesh.triangles = std::move(triangles);
  if (hasUvs) mesh.cornerUvs = std::move(uvs);
  return perm;
}

}  // namespace kinvis
