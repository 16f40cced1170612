#pragma once
// Per-vertex principal curvatures and directions of a triangle mesh: the curvature field the
// surface domain interpolates for principal-direction rules (paper Sec. IV-B). Decision record
// with measured accuracy and speed of each estimator: docs/curvature.md.
#include <cstdint>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Which estimator computeCurvature uses.
enum class CurvatureMethod {
  /// Weighted least-squares fit of a height function over the vertex's k-ring in a local
  /// tangent frame, normal refined by the fit (most accurate on irregular meshes; default).
  HeightFit,
  /// Rusinkiewicz 2004 per-face second-fundamental-form fit, averaged at vertices (reference).
  FaceTensor,
};

/// Method knobs; the defaults meet the accuracy and speed targets of docs/curvature.md.
struct CurvatureOptions {
  CurvatureMethod method = CurvatureMethod::HeightFit;
  /// HeightFit: neighbourhood size in edge rings (1 or 2).
  int rings = 2;
  /// HeightFit: polynomial degree of the height function (2 = quadric, 3 = cubic).
  int degree = 3;
  /// HeightFit: also fit a z^2 term (exact on circles and spheres; removes the
  /// (edge/radius)^2 bias of |k|, docs/curvature.md).
  bool circleTerm = true;
  /// HeightFit: how many times the fit is redone in the frame of the fitted normal (0..3; the
  /// exact graph formulas already account for the fitted slope, so 0 loses nothing measurable).
  int normalIterations = 0;
  /// Worker threads (0 = kinvis::threadCount()); results do not depend on it.
  int threads = 0;
};

/// Per-vertex curvature; all arrays #V long, world frame, double precision.
struct VertexCurvature {
  std::vector<Vec3d> normal;   ///< unit outward-ish vertex normal (area-weighted, then refined)
  std::vector<Vec3d> d1, d2;   ///< unit principal directions (d1 for k1), tangent, orthogonal
  std::vector<double> k1, k2;  ///< principal curvatures, 1/world units, |k1| >= |k2|
                               ///< (signed: positive = convex for outward normals)

  /// Number of vertices.
  int32_t size() const { return int32_t(k1.size()); }
};

/// Computes the curvature of every vertex. Isolated vertices get normal (0,0,1), k1 = k2 = 0 and
/// an arbitrary orthonormal frame; boundary and low-valence vertices always get finite values.
VertexCurvature computeCurvature(const TriMesh& mesh, const CurvatureOptions& options = {});

}  // namespace kinvis
