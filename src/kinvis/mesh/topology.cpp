#include "kinvis/mesh/topology.hpp"

#include <algorithm>
#include <numeric>

namespace kinvis {

MeshTopology MeshTopology::build(const TriMesh& mesh) {
  const int32_t nf = mesh.faceCount();
  MeshTopology topo;
  topo.across.assign(nf, {-1, -1, -1});
  topo.acrossEdge.assign(nf, {-1, -1, -1});

  // Sort half-edges by their undirected key; equal keys are the faces sharing an edge.
  struct HalfEdge {
    uint64_t key;
    int32_t face;
    int8_t edge;
  };
  std::vector<HalfEdge> half(size_t(nf) * 3);
  for (int32_t f = 0; f < nf; ++f)
    for (int8_t e = 0; e < 3; ++e) {
      uint32_t a = uint32_t(mesh.triangles[f][e]), b = uint32_t(mesh.triangles[f][(e + 1) % 3]);
      if (a > b) std::swap(a, b);
      half[size_t(f) * 3 + e] = {(uint64_t(a) << 32) | b, f, e};
    }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });
  for (size_t i = 0; i < half.size();) {
    size_t j = i + 1;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    if (j - i == 2) {
      const HalfEdge &p = half[i], &q = half[i + 1];
      topo.across[p.face][p.edge] = q.face;
      topo.acrossEdge[p.face][p.edge] = q.edge;
      topo.across[q.face][q.edge] = p.face;
      topo.acrossEdge[q.face][q.edge] = p.edge;
    } else if (j - i == 1) {
      ++topo.boundaryEdges;
    } else {
      ++topo.nonManifoldEdges;
    }
    i = j;
  }

  // Connected components by flood fill over the adjacency.
  topo.component.assign(nf, -1);
  std::vector<int32_t> stack;
  for (int32_t seed = 0; seed < nf; ++seed) {
    if (topo.component[seed] >= 0) continue;
    const int32_t c = topo.componentCount++;
    topo.component[seed] = c;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int32_t f = stack.back();
      stack.pop_back();
      for (int32_t g : topo.across[f])
        if (g >= 0 && topo.component[g] < 0) {
          topo.component[g] = c;
          stack.push_back(g);
        }
    }
  }
  return topo;
}

}  // namespace kinvis
