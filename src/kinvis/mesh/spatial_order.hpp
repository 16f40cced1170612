#pragma once
// Space-filling memory order for meshes (issue 19): a mesh stored in random order makes every
// particle's lookups (face, three vertices, three tensors) miss the cache. Faces are put in
// Morton order of their centroids and vertices in the order the faces first use them, so faces
// and vertices that are near on the surface are near in memory. The order depends only on the
// surface (positions and triangles), not on how the file listed them: the same surface stored
// in any vertex and face order comes out identical, bit for bit.
#include <cstdint>
#include <vector>

#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Where each element went: newVertex[old] (-1: none) and oldFace[new].
struct MeshPermutation {
  std::vector<int32_t> newVertex;
  std::vector<int32_t> oldFace;
};

/// The 63-bit Morton code of p in box (21 bits per axis over the box's largest side).
uint64_t mortonKey(const Vec3f& p, const Box3& box);

/// Reorders mesh in place: each triangle's corners rotated (orientation kept) to start at its
/// lexicographically smallest position, faces sorted by the Morton code of their centroid (ties
/// by corner positions), vertices numbered in order of first use by the sorted faces (vertices no
/// face uses keep their relative order, after the rest). cornerUvs move and rotate with their
/// faces; vertexOfFileVertex is composed with the renumbering (an empty one, meaning "this order
/// is the file's", becomes explicit), so fileOrder() still lists the file's vertices in order.
MeshPermutation reorderSpatially(TriMesh& mesh);

}  // namespace kinvis
