#include "kinvis/mesh/mesh_info.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/mesh/topology.hpp"

namespace kinvis {

ValueSpread spreadOf(std::vector<double> values) {
  ValueSpread s;
  if (values.empty()) return s;
  const auto rank = [&](double q) {
    const size_t i = std::min(values.size() - 1, size_t(std::llround(q * double(values.size() - 1))));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(i), values.end());
    return values[i];
  };
  s.p5 = rank(0.05), s.median = rank(0.5), s.p95 = rank(0.95);
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  s.min = *lo, s.max = *hi;
  return s;
}

MeshInfo describeMesh(const TriMesh& mesh, int32_t degenerateDropped, const CurvatureOptions& options) {
  MeshInfo info;
  info.vertices = mesh.vertexCount();
  info.faces = mesh.faceCount();
  info.fileVertices = mesh.fileVertexCount();
  for (int32_t v : mesh.fileOrder()) info.unusedFileVertices += v < 0 ? 1 : 0;
  const MeshTopology topo = MeshTopology::build(mesh);
  info.components = topo.componentCount;
  info.boundaryEdges = topo.boundaryEdges;
  info.nonManifoldEdges = topo.nonManifoldEdges;
  info.degenerateDropped = degenerateDropped;
  info.bounds = mesh.bounds();
  info.area = mesh.area();
  const VertexCurvature c = computeCurvature(mesh, options);
  info.k1 = spreadOf(c.k1);
  info.k2 = spreadOf(c.k2);
  return info;
}

CoordinateResolution coordinateResolution(const TriMesh& mesh) {
  CoordinateResolution r;
  for (const Vec3f& p : mesh.positions) r.largest = std::max(r.largest, double(p.cwiseAbs().maxCoeff()));
  const float largest = float(r.largest);
  r.step = double(std::nextafter(largest, std::numeric_limits<float>::infinity()) - largest);
  const size_t faces = mesh.triangles.size();
  if (faces == 0) return r;
  constexpr size_t kFaces = 200000;
  std::vector<double> edges;
  const size_t used = std::min(faces, kFaces);
  edges.reserve(3 * used);
  for (size_t k = 0; k < used; ++k) {
    const auto& t = mesh.triangles[k * faces / used];
    for (int e = 0; e < 3; ++e)
      edges.push_back(double((mesh.positions[size_t(t[size_t(e)])] - mesh.positions[size_t(t[size_t((e + 1) % 3)])]).norm()));
  }
  r.medianEdge = spreadOf(std::move(edges)).median;
  return r;
}

void warnIfCoordinatesCoarse(const TriMesh& mesh, const std::string& source) {
  const CoordinateResolution r = coordinateResolution(mesh);
  if (!(r.medianEdge > 0) || r.step < 0.01 * r.medianEdge) return;
  const Box3 box = mesh.bounds();
  const Vec3f centre = box.center();
  ClassicOStream what;
  what.precision(3);
  what << source << ": coordinates reach " << r.largest << " for a shape " << box.diagonal()
       << " across: as 32-bit floats, as kinvis holds them, they come in steps of " << r.step << ", "
       << 100 * r.step / r.medianEdge << " % of its median edge (" << r.medianEdge << "), so "
       << (r.step >= 0.25 * r.medianEdge ? "its triangles collapse and its shape is lost"
                                         : "its curvature, and the directions particles follow, are noisy")
       << "; move the mesh near the origin (subtract about " << centre.x() << " " << centre.y() << " "
       << centre.z() << ") before loading it";
  log::warning(what.str());
}

}  // namespace kinvis
