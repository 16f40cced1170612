#pragma once
// Per-edge adjacency: the triangle across each edge, for walking particles over the surface.
#include <array>
#include <cstdint>
#include <vector>

#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Edge e of face f runs from triangles[f][e] to triangles[f][(e+1)%3].
/// across[f][e] is the face on the other side, or -1 on a boundary or non-manifold edge
/// (more than two faces, or two faces with inconsistent orientation are still joined);
/// acrossEdge[f][e] is that edge's index inside the neighbouring face.
struct MeshTopology {
  std::vector<std::array<int32_t, 3>> across;
  std::vector<std::array<int8_t, 3>> acrossEdge;
  std::vector<int32_t> component;  ///< connected component of each face (0..componentCount-1)
  int32_t componentCount = 0;
  int32_t boundaryEdges = 0;       ///< edges with one face
  int32_t nonManifoldEdges = 0;    ///< edges with three or more faces (treated as boundaries)

  /// Builds adjacency for mesh.
  static MeshTopology build(const TriMesh& mesh);
};

}  // namespace kinvis
