#include "kinvis/mesh/mesh_info.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace kinvis
