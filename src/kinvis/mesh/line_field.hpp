#pragma once
// A smooth line field (2-direction field) over a mesh that agrees with the first principal
// direction where that is defined and fills umbilic and flat regions, where it is not (beyond
// the paper: its Sec. IX limitation). Each vertex's direction d1 becomes the traceless tangent
// tensor Q = (d1 d1^T - d2 d2^T) / 2 (sign-free: d and -d give the same Q); the field X minimises
//     sum_v A_v a_v |X_v - Q_v|^2 + l^2 sum_edges w_e |X_u - X_v|^2,
// a_v the PCD confidence c_m at v, w_e clamped cotangent weights, l twice the mean edge length:
// where c_m is high X follows Q, where it vanishes X is the harmonic fill from around. The same
// system on the scalar 1/2 gives W, so |X| / W in [0, 1] says how well the directions that fill a
// point agree (1: one direction; 0: they cancel, at the field's unavoidable singularities).
#include <array>
#include <vector>

#include "kinvis/mesh/curvature.hpp"
#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Per vertex: X as (xx, xy, xz, yy, yz, zz) in world coordinates and W.
struct LineField {
  std::vector<std::array<float, 6>> tensor;
  std::vector<float> weight;
};

/// Solves for the smooth line field of `mesh` with its curvature; `flat` as in principalFrame
/// (curvatures below it count as no direction).
LineField smoothLineField(const TriMesh& mesh, const VertexCurvature& curvature, float flat);

/// The line field's direction and coherence at a point with unit normal n, from the tensor and
/// weight interpolated there.
struct LineDirection {
  Vec3f direction;  ///< unit tangent (sign arbitrary)
  float coherence;  ///< |X| / W restricted to the tangent plane, in [0, 1]
};
LineDirection lineDirection(const std::array<float, 6>& tensor, float weight, const Vec3f& n);

}  // namespace kinvis
