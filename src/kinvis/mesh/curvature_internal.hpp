#pragma once
// Private pieces shared by the curvature estimators (curvature*.cpp); not part of the API.
#include <cstdint>
#include <vector>

#include "kinvis/mesh/curvature.hpp"

namespace kinvis::curvature_detail {

/// Vertex neighbourhoods in compressed rows: the neighbours of v are
/// index[offset[v]] .. index[offset[v+1]-1], sorted, without v itself.
struct VertexRings {
  std::vector<int32_t> offset;  ///< #V+1 row starts
  std::vector<int32_t> index;   ///< neighbour vertex ids
};

/// Asks the kernel to back [data, data+bytes) with huge pages where it supports that (Linux
/// transparent huge pages in madvise mode); a no-op elsewhere or for small ranges. Call it before
/// the memory is first touched: on this machine, 4 KiB page faults of the #V-sized arrays cost
/// ~40% of the whole computation (docs/curvature.md).
void adviseHugePages(void* data, size_t bytes);

/// Resizes v to n elements through a fresh allocation advised for huge pages.
template <class T>
void resizeLarge(std::vector<T>& v, size_t n) {
  std::vector<T>().swap(v);
  v.reserve(n);
  adviseHugePages(v.data(), n * sizeof(T));
  v.resize(n);
}

/// The 1-ring (edge-connected vertices) of every vertex.
VertexRings buildOneRing(const TriMesh& mesh);

/// Area-weighted vertex normals, unit length; (0,0,1) for vertices no face uses.
std::vector<Vec3d> areaWeightedNormals(const TriMesh& mesh);

/// Vertex normals with Max's (1999) weights: the face normal over the product of the squared
/// lengths of the two edges at the corner; exact on spheres, better than area weights on
/// irregular meshes (what the face-tensor estimator differentiates). Unit; (0,0,1) if unused.
std::vector<Vec3d> maxWeightedNormals(const TriMesh& mesh);

/// Any unit vectors t1, t2 with (t1, t2, n) a right-handed orthonormal frame.
void tangentFrame(const Vec3d& n, Vec3d& t1, Vec3d& t2);

/// Stores vertex v from a symmetric 2x2 shape operator [[a, b], [b, c]] given in the orthonormal
/// tangent basis (e1, e2) of unit normal n: sorts so that |k1| >= |k2|, d2 = n x d1.
void storePrincipal(VertexCurvature& out, int32_t v, const Vec3d& n, const Vec3d& e1,
                    const Vec3d& e2, double a, double b, double c);

/// Resizes every array of out to vertexCount.
void resizeCurvature(VertexCurvature& out, int32_t vertexCount);

/// CurvatureMethod::HeightFit into out (already sized).
void heightFitCurvature(const TriMesh& mesh, const CurvatureOptions& options, int threads,
                        VertexCurvature& out);

/// CurvatureMethod::FaceTensor into out (already sized).
void faceTensorCurvature(const TriMesh& mesh, VertexCurvature& out);

}  // namespace kinvis::curvature_detail
