#include "kinvis/mesh/topology.hpp"

#include <algorithm>
#include <bit>
#include <numeric>
#include <string>

#include "kinvis/core/log.hpp"

namespace kinvis {

MeshTopology MeshTopology::build(const TriMesh& mesh) {
  const int32_t nf = mesh.faceCount();
  MeshTopology topo;
  topo.across.assign(nf, {-1, -1, -1});
  topo.acrossEdge.assign(nf, {-1, -1, -1});

  // Sort half-edges by their undirected edge (a < b), faces in order within an edge: a stable
  // radix sort of half-edges made in face order, several times faster than a comparison sort on
  // a million triangles. Equal edges are the faces sharing one. A half-edge is 12 bytes: its
  // edge and its index 3 f + e.
  struct HalfEdge {
    uint32_t a, b, index;
  };
  const uint32_t vertexBits = uint32_t(std::bit_width(uint32_t(std::max(mesh.vertexCount(), 1))));
  const auto key = [&](const HalfEdge& h) { return (uint64_t(h.a) << vertexBits) | h.b; };
  std::vector<HalfEdge> half(size_t(nf) * 3), scratch(half.size());
  for (int32_t f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = uint32_t(mesh.triangles[f][e]), b = uint32_t(mesh.triangles[f][(e + 1) % 3]);
      half[size_t(f) * 3 + size_t(e)] = {std::min(a, b), std::max(a, b), uint32_t(f) * 3 + uint32_t(e)};
    }
  constexpr uint32_t kDigitBits = 11, kDigits = 1u << kDigitBits;
  std::vector<size_t> start(kDigits + 1);
  for (uint32_t shift = 0; shift < 2 * vertexBits; shift += kDigitBits) {
    std::fill(start.begin(), start.end(), 0);
    for (const HalfEdge& h : half) ++start[((key(h) >> shift) & (kDigits - 1)) + 1];
    for (size_t d = 1; d <= kDigits; ++d) start[d] += start[d - 1];
    for (const HalfEdge& h : half) scratch[start[(key(h) >> shift) & (kDigits - 1)]++] = h;
    half.swap(scratch);
  }
  scratch = {};
  for (size_t i = 0; i < half.size();) {
    size_t j = i + 1;
    while (j < half.size() && half[j].a == half[i].a && half[j].b == half[i].b) ++j;
    if (j - i == 2) {
      const uint32_t p = half[i].index, q = half[i + 1].index;
      topo.across[p / 3][p % 3] = int32_t(q / 3);
      topo.acrossEdge[p / 3][p % 3] = int8_t(q % 3);
      topo.across[q / 3][q % 3] = int32_t(p / 3);
      topo.acrossEdge[q / 3][q % 3] = int8_t(p % 3);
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
