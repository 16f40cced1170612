#include "kinvis/mesh/tri_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "kinvis/core/error.hpp"
#include "kinvis/mesh/closed_surface.hpp"

namespace kinvis {

Box3 TriMesh::bounds() const {
  Box3 box;
  for (const Vec3f& p : positions) box.extend(p);
  return box;
}

Vec3f TriMesh::faceNormal(int32_t f) const {
  const auto& t = triangles[f];
  const Vec3f n = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
  const float len = n.norm();
  return len > 0 ? Vec3f(n / len) : Vec3f(0, 0, 1);
}

float TriMesh::faceArea(int32_t f) const {
  const auto& t = triangles[f];
  return 0.5f * (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]).norm();
}

double TriMesh::area() const {
  double a = 0;
  for (int32_t f = 0; f < faceCount(); ++f) a += faceArea(f);
  return a;
}

int32_t TriMesh::fileVertexCount() const {
  return vertexOfFileVertex.empty() ? vertexCount() : int32_t(vertexOfFileVertex.size());
}

std::vector<int32_t> TriMesh::fileOrder() const {
  if (!vertexOfFileVertex.empty()) return vertexOfFileVertex;
  std::vector<int32_t> order(positions.size());
  for (size_t v = 0; v < order.size(); ++v) order[v] = int32_t(v);
  return order;
}

namespace {

// Renumbers the file-vertex map after vertices moved: remap[old] = new index or -1.
void remapFileVertices(TriMesh& mesh, const std::vector<int32_t>& remap) {
  for (int32_t& v : mesh.vertexOfFileVertex)
    if (v >= 0) v = remap[v];
}

}  // namespace

CleanReport cleanMesh(TriMesh& mesh, const CleanOptions& options) {
  CleanReport report;
  if (options.weld) {
    std::vector<int32_t> remap;
    std::vector<Vec3f> kept(size_t(equalPositionClasses(mesh.positions, remap)));
    for (size_t v = mesh.positions.size(); v-- > 0;) kept[remap[v]] = mesh.positions[v];
    report.weldedVertices = int32_t(mesh.positions.size() - kept.size());
    if (report.weldedVertices > 0) {
      mesh.positions = std::move(kept);
      for (auto& t : mesh.triangles)
        for (auto& i : t) i = remap[i];
      remapFileVertices(mesh, remap);
    }
  }

  double meanEdge2 = 0;
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    const auto& t = mesh.triangles[f];
    meanEdge2 += (mesh.positions[t[1]] - mesh.positions[t[0]]).squaredNorm();
  }
  meanEdge2 /= std::max<int32_t>(1, mesh.faceCount());
  const double minArea = options.degenerateArea * meanEdge2;
  auto degenerate = [&](const std::array<int32_t, 3>& t) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
    const Vec3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(),
                c = mesh.positions[t[2]].cast<double>();
    return 0.5 * (b - a).cross(c - a).norm() <= minArea;
  };
  const size_t before = mesh.triangles.size();
  const bool hasUvs = !mesh.cornerUvs.empty();
  KINVIS_CHECK(!hasUvs || mesh.cornerUvs.size() == before,
               "cornerUvs must have one entry per face");
  size_t kept = 0;  // compacts triangles and their corner UVs together
  for (size_t f = 0; f < before; ++f) {
    if (degenerate(mesh.triangles[f])) continue;
    mesh.triangles[kept] = mesh.triangles[f];
    if (hasUvs) mesh.cornerUvs[kept] = mesh.cornerUvs[f];
    ++kept;
  }
  mesh.triangles.resize(kept);
  if (hasUvs) mesh.cornerUvs.resize(kept);
  report.droppedDegenerate = int32_t(before - kept);

  if (options.dropUnused) {
    std::vector<int32_t> remap(mesh.positions.size(), -1);
    std::vector<Vec3f> kept;
    for (auto& t : mesh.triangles)
      for (auto& i : t) {
        if (remap[i] < 0) {
          remap[i] = int32_t(kept.size());
          kept.push_back(mesh.positions[i]);
        }
        i = remap[i];
      }
    report.droppedUnusedVertices = int32_t(mesh.positions.size() - kept.size());
    mesh.positions = std::move(kept);
    remapFileVertices(mesh, remap);
  }
  return report;
}

void validateMesh(const TriMesh& mesh, const std::string& source) {
  if (mesh.positions.empty() || mesh.triangles.empty())
    throw InputError(source, "", "no triangles found; expected a triangle mesh");
  for (size_t v = 0; v < mesh.positions.size(); ++v)
    if (!mesh.positions[v].allFinite())
      throw InputError(source, "vertex " + std::to_string(v),
                       "coordinate is NaN or infinite; expected finite numbers");
  Vec3d lo = mesh.positions[0].cast<double>(), hi = lo;
  for (const Vec3f& p : mesh.positions) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  if (const double diagonal = (hi - lo).norm();
      diagonal > 0 && !(diagonal >= kMinMeshDiagonal && diagonal <= kMaxMeshDiagonal)) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the shape is %.3g world units across; expected between %.0e and %.0e (scale its coordinates)",
                  diagonal, kMinMeshDiagonal, kMaxMeshDiagonal);
    throw InputError(source, "bounding box", text);
  }
  const auto n = mesh.vertexCount();
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int32_t i : mesh.triangles[f])
      if (i < 0 || i >= n)
        throw InputError(source, "face " + std::to_string(f),
                         "vertex index " + std::to_string(i) + " out of range; expected 0.." +
                             std::to_string(n - 1));
  for (int32_t i : mesh.vertexOfFileVertex)
    KINVIS_CHECK(i >= -1 && i < n, "vertexOfFileVertex must index the mesh's vertices");
}

}  // namespace kinvis
