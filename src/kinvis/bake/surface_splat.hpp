#pragma once
// Splatting particles into a surface atlas (Sec. V-A): each particle becomes a disc of a world
// radius on the surface, drawn into the texels that show that part of the surface, across chart
// seams; one coverage image per frame of the baked sequence.
#include <array>
#include <cstdint>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/mesh/atlas.hpp"
#include "kinvis/mesh/topology.hpp"
#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Fraction of the disc radius inside which a splat has full weight; the edge falls off beyond it.
inline constexpr float kSplatSoftEdgeStart = 0.6f;

/// Weight of a disc of world radius `radius` at world distance `distance` from its centre: 1 up to
/// 0.6 radius, then 1 - smoothstep to 0 at the radius. Integrates to 0.648 pi radius^2.
float splatWeight(float distance, float radius);

/// Gutter filling of an atlas image: (gutter texel, owned texel it copies) pairs, ring by ring
/// outward from the owned texels (texelFace >= 0) up to `gutter` rings, nearest first.
std::vector<std::array<int32_t, 2>> gutterSources(const std::vector<int32_t>& texelFace, int size, int gutter);

/// Draws surface discs into atlas-sized coverage images. Immutable after construction, so
/// several threads may splat into different images at once.
class SurfaceSplatter {
 public:
  /// Rasterizes the atlas once (texel surface points, gutter sources); the mesh may be freed after.
  SurfaceSplatter(const TriMesh& mesh, const MeshTopology& topology, const SurfaceAtlas& atlas);
  /// Adds a disc of world radius `radius` centred at the surface point (face, u, v) — u, v the barycentric weights of vertices 1 and 2, as in ParticleSet — into `coverage` (size*size floats in [0,1], row-major, row j = texel row j) with a soft edge, keeping the maximum with what is there. The disc continues across chart borders onto neighbouring faces (walk the adjacency from `face` while faces are within `radius` of the centre).
  void splat(int32_t face, float u, float v, float radius, float* coverage) const;
  /// Copies each chart's edge texels outward into its gutter, so bilinear filtering and mipmaps never bring in empty or foreign texels.
  void dilate(float* coverage) const;

  /// Texels per side of the images splat and dilate work on.
  int size() const { return size_; }
  /// Face owning each texel (row-major), -1 for gutter and empty texels.
  const std::vector<int32_t>& texelFace() const { return texelFace_; }
  /// Number of texels dilate writes (gutter texels within the gutter width of a chart).
  size_t gutterTexelCount() const { return dilation_.size(); }

 private:
  // Per face: what splat needs to visit the face's texels near a disc centre.
  struct FaceMap {
    std::array<Vec3f, 3> corner;     // world corner positions
    std::array<Vec2f, 3> uv;         // texel-space corners
    Eigen::Matrix<float, 2, 3> toUv; // world offset from corner 0 -> texel offset (in the face plane)
    float stretch = 0;               // largest texels per world unit of toUv
    std::array<int, 4> box{};        // texel bounds i0, j0, i1, j1 of the face's texels
  };
  int size_ = 0;
  std::vector<FaceMap> faces_;
  std::vector<std::array<int32_t, 3>> across_;  // per face and edge: neighbouring face or -1
  std::vector<int32_t> texelFace_;              // per texel: owning face or -1
  std::vector<std::array<int32_t, 2>> dilation_;  // (gutter texel, owned texel it copies), nearest first
};

}  // namespace kinvis
