#pragma once
// The level-set analogue of mesh/line_field.hpp (beyond the paper: its Sec. IX limitation): a
// smooth line field over a volume that agrees with the first principal direction of the level
// sets where that is defined and fills umbilic and flat regions, where it is not. On a grid of
// nodes over the volume's index space, sigma / 3 apart, each node's level-set frame gives the
// sign-free tensor Q = (d1 d1^T - d2 d2^T) / 2 weighted by its confidence c_m; the field is the
// normalised convolution
//     X = G_sigma * (c_m Q),  W = G_sigma * (c_m / 2),  sigma = 1/20 of the box diagonal,
// a mean of the directions around a point in which those that are defined count most, so where
// c_m vanishes X carries the directions of the defined region around. At a particle, X is
// restricted to the tangent plane of its level set (lineDirection), and |X| / W in [0, 1] says
// how well the directions that fill it agree (1: one direction; 0: they cancel).
#include <array>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/mesh/line_field.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {

class GridLineField {
 public:
  GridLineField() = default;
  /// Builds the field of `fields`' level sets; `flat` as in levelSetFrame (curvatures below it
  /// count as no direction).
  GridLineField(const VolumeFields& fields, float flat);

  /// The field's direction and coherence at world position p (clamped to the grid), restricted
  /// to the plane normal to n.
  LineDirection at(const Vec3f& p, const Vec3f& n) const;
  /// Nodes per axis.
  const Vec3i& dims() const { return dims_; }

 private:
  Vec3i dims_{0, 0, 0};
  float step_ = 1;                          // voxels (index units) between nodes
  Mat3f nodeFromWorld_ = Mat3f::Identity();  // fractional node index of a world offset
  Vec3f origin_{0, 0, 0};                    // world position of node (0, 0, 0)
  std::vector<std::array<float, 7>> nodes_;  // X (xx, xy, xz, yy, yz, zz) and W per node
};

}  // namespace kinvis
