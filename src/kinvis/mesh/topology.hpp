#pragma once
// Per-edge adjacency: the triangle across each edge, for walking particles over the surface.
#include <array>
#include <cstdint>
#include <string>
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

/// What orientCoherently did.
struct OrientReport {
  int32_t flipped = 0;          ///< triangles turned to face as their neighbours do
  int32_t nonOrientable = 0;    ///< components left as they were: no orientation agrees all round (a Moebius strip)
};

/// Turns triangles (swapping two corners, and their cornerUvs) so that every two sharing an edge
/// run it in opposite directions, as a consistently oriented surface's do: an STL soup often has
/// facets facing the other way, whose normals then cancel their neighbours' in the vertex
/// normals and curvature. In each component the orientation most of its triangles already have
/// is kept, so a consistent mesh is left as it is. `topology` is mesh's (MeshTopology::build);
/// it stays valid (a turned face keeps its neighbours; only the edge numbering within it moves,
/// so build it again before walking).
OrientReport orientCoherently(TriMesh& mesh, const MeshTopology& topology);

/// orientCoherently for a mesh as it is loaded, with one warning naming `source` and the count
/// where triangles were turned (and a debug line for a component no orientation fits).
void orientAsNeighbours(TriMesh& mesh, const std::string& source);

}  // namespace kinvis
