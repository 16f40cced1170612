#include "kinvis/mesh/topology.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "kinvis/core/log.hpp"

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

OrientReport orientCoherently(TriMesh& mesh, const MeshTopology& topology) {
  const int32_t nf = mesh.faceCount();
  // flip[f]: whether face f must turn to agree with its component's first face; -1 unvisited.
  std::vector<int8_t> flip(size_t(nf), -1);
  std::vector<int32_t> stack, members;
  OrientReport report;
  for (int32_t seed = 0; seed < nf; ++seed) {
    if (flip[size_t(seed)] >= 0) continue;
    members.clear();
    flip[size_t(seed)] = 0;
    stack.push_back(seed);
    bool orientable = true;
    while (!stack.empty()) {
      const int32_t f = stack.back();
      stack.pop_back();
      members.push_back(f);
      const auto& t = mesh.triangles[size_t(f)];
      for (int e = 0; e < 3; ++e) {
        const int32_t g = topology.across[size_t(f)][size_t(e)];
        if (g < 0) continue;
        // The shared edge runs the same way in both faces when g's edge starts where f's does.
        const int eg = topology.acrossEdge[size_t(f)][size_t(e)];
        const bool sameWay = mesh.triangles[size_t(g)][size_t(eg)] == t[size_t(e)];
        const int8_t want = int8_t(flip[size_t(f)] ^ int8_t(sameWay));
        if (flip[size_t(g)] < 0) {
          flip[size_t(g)] = want;
          stack.push_back(g);
        } else if (flip[size_t(g)] != want) {
          orientable = false;
        }
      }
    }
    if (!orientable) {
      ++report.nonOrientable;
      for (int32_t f : members) flip[size_t(f)] = 0;
      continue;
    }
    // Keep the orientation most of the component has.
    const size_t turned = size_t(std::count_if(members.begin(), members.end(), [&](int32_t f) { return flip[size_t(f)] == 1; }));
    if (2 * turned > members.size())
      for (int32_t f : members) flip[size_t(f)] = int8_t(1 - flip[size_t(f)]);
  }
  const bool uvs = mesh.cornerUvs.size() == size_t(nf);
  for (int32_t f = 0; f < nf; ++f) {
    if (flip[size_t(f)] != 1) continue;
    std::swap(mesh.triangles[size_t(f)][1], mesh.triangles[size_t(f)][2]);
    if (uvs) std::swap(mesh.cornerUvs[size_t(f)][1], mesh.cornerUvs[size_t(f)][2]);
    ++report.flipped;
  }
  return report;
}

void orientAsNeighbours(TriMesh& mesh, const std::string& source) {
  const OrientReport report = orientCoherently(mesh, MeshTopology::build(mesh));
  if (report.flipped > 0)
    log::warning(source + ": turned " + std::to_string(report.flipped) + " of " + std::to_string(mesh.faceCount()) +
                 " triangles to face as their neighbours do (the file's facets are not consistently oriented)");
  if (report.nonOrientable > 0)
    log::debug(source + ": " + std::to_string(report.nonOrientable) +
               " component(s) cannot be oriented consistently (a Moebius strip); left as they are");
}

}  // namespace kinvis
