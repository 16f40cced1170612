// Texel-level views of an atlas: rasterization (which surface point each texel shows), the check
// of a file's UVs, and the seam-split mesh a renderer draws.
#include <cmath>
#include <string>

#include "kinvis/core/error.hpp"
#include "kinvis/mesh/atlas_internal.hpp"

namespace kinvis {

using atlas_detail::forEachTexelIn;
using atlas_detail::signedArea;

AtlasTexels rasterizeAtlas(const TriMesh& mesh, const SurfaceAtlas& atlas) {
  KINVIS_CHECK(int32_t(atlas.uv.size()) == mesh.faceCount(), "atlas built for another mesh");
  AtlasTexels out;
  out.size = atlas.size;
  const size_t n = size_t(atlas.size) * atlas.size;
  out.face.assign(n, -1);
  out.point.assign(n, Vec3f::Zero());
  std::vector<int32_t> count(mesh.faceCount(), 0);
  // A small negative inset takes centres on shared edges; the lower face index keeps them.
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3f &p0 = mesh.positions[t[0]], &p1 = mesh.positions[t[1]], &p2 = mesh.positions[t[2]];
    forEachTexelIn(atlas.uv[f][0], atlas.uv[f][1], atlas.uv[f][2], atlas.size, -1e-6,
                   [&](int i, int j, double w0, double w1, double w2) {
                     const size_t at = size_t(j) * atlas.size + i;
                     if (out.face[at] >= 0) return;
                     out.face[at] = f;
                     ++count[f];
                     out.point[at] = float(w0) * p0 + float(w1) * p1 + float(w2) * p2;
                   });
  }
  // Faces that hold no texel centre take the texel under their centroid, unless its owner would
  // be left with none.
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    if (count[f] > 0) continue;
    const Vec2f c = (atlas.uv[f][0] + atlas.uv[f][1] + atlas.uv[f][2]) / 3.f;
    const int i = std::clamp(int(std::floor(c.x())), 0, atlas.size - 1);
    const int j = std::clamp(int(std::floor(c.y())), 0, atlas.size - 1);
    const size_t at = size_t(j) * atlas.size + i;
    const int32_t owner = out.face[at];
    if (owner >= 0 && count[owner] < 2) {
      ++out.facesWithoutTexels;
      continue;
    }
    if (owner >= 0) --count[owner];
    out.face[at] = f;
    ++count[f];
    const auto& t = mesh.triangles[f];
    out.point[at] = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.f;
  }
  return out;
}

std::string checkFileUvs(const TriMesh& mesh, int size) {
  if (mesh.cornerUvs.empty()) return "the mesh has no texture coordinates";
  if (mesh.cornerUvs.size() != mesh.triangles.size())
    return "texture coordinates for " + std::to_string(mesh.cornerUvs.size()) + " of " +
           std::to_string(mesh.triangles.size()) + " faces";
  constexpr float kSlack = 1e-5f;
  for (size_t f = 0; f < mesh.cornerUvs.size(); ++f) {
    const auto& uv = mesh.cornerUvs[f];
    for (const Vec2f& p : uv) {
      if (!p.allFinite()) return "face " + std::to_string(f) + " has non-finite texture coordinates";
      if (p.minCoeff() < -kSlack || p.maxCoeff() > 1 + kSlack)
        return "face " + std::to_string(f) + " has texture coordinates outside [0,1] (" + std::to_string(p.x()) +
               ", " + std::to_string(p.y()) + "): tiled or unnormalized UVs";
    }
    if (std::abs(signedArea(uv[0], uv[1], uv[2])) <= 1e-14)
      return "face " + std::to_string(f) + " has zero-area texture coordinates";
  }
  // Overlap at texel resolution: a texel centre strictly inside two faces' UV triangles.
  std::vector<int32_t> owner(size_t(size) * size, -1);
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    const auto& uv = mesh.cornerUvs[f];
    int32_t other = -1;
    forEachTexelIn(Vec2f(uv[0] * float(size)), Vec2f(uv[1] * float(size)), Vec2f(uv[2] * float(size)), size, 1e-4,
                   [&](int i, int j, double, double, double) {
                     int32_t& o = owner[size_t(j) * size + i];
                     if (o >= 0 && other < 0) other = o;
                     o = f;
                   });
    if (other >= 0)
      return "the texture coordinates of faces " + std::to_string(other) + " and " + std::to_string(f) +
             " overlap (shared or mirrored UV islands)";
  }
  return "";
}

AtlasMesh makeAtlasMesh(const TriMesh& mesh, const SurfaceAtlas& atlas) {
  KINVIS_CHECK(int32_t(atlas.uv.size()) == mesh.faceCount(), "atlas built for another mesh");
  std::vector<Vec3f> vertexNormal(mesh.positions.size(), Vec3f::Zero());
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3f n = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (int32_t v : t) vertexNormal[v] += n;  // |n| = 2 area: area-weighted
  }
  for (Vec3f& n : vertexNormal) n = n.norm() > 0 ? Vec3f(n.normalized()) : Vec3f(0, 0, 1);

  // One output vertex per (source vertex, UV) pair; copies of a vertex are chained from first[v].
  AtlasMesh out;
  std::vector<int32_t> first(mesh.positions.size(), -1), next;
  out.triangles.resize(mesh.faceCount());
  const float inv = 1.f / float(atlas.size);
  for (int32_t f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t v = mesh.triangles[f][k];
      const Vec2f uv = atlas.uv[f][k] * inv;
      int32_t id = first[v];
      while (id >= 0 && out.uv[id] != uv) id = next[id];
      if (id < 0) {
        id = int32_t(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        out.normals.push_back(vertexNormal[v]);
        out.uv.push_back(uv);
        next.push_back(first[v]);
        first[v] = id;
      }
      out.triangles[f][k] = id;
    }
  return out;
}

}  // namespace kinvis
