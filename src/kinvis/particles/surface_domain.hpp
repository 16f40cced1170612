#pragma once
// Particles on a triangle mesh (DESIGN.md "Domain", Sec. IV-A): a particle is (face, barycentric
// u, v) and moves by walking across edges, its direction unfolded into the next triangle;
// boundary and non-manifold edges reflect it. Curvature is a per-vertex tensor, interpolated
// inside a triangle (so the first principal direction is never averaged with a flipped sign).
#include <memory>
#include <mutex>
#include <vector>

#include "kinvis/mesh/curvature.hpp"
#include "kinvis/mesh/line_field.hpp"
#include "kinvis/mesh/topology.hpp"
#include "kinvis/mesh/tri_mesh.hpp"
#include "kinvis/particles/domain.hpp"

namespace kinvis {

/// Result of walking one particle along the surface.
struct SurfaceWalk {
  int32_t face;
  float u, v;          ///< barycentric weights of the face's vertices 1 and 2
  Vec3f direction;     ///< unit, in the final face's plane
  int32_t edgesCrossed = 0;
  bool hitBoundary = false;
};

/// The mesh domain.
class SurfaceDomain final : public Domain {
 public:
  /// Takes a cleaned, validated mesh and computes its curvature.
  explicit SurfaceDomain(TriMesh mesh);
  /// Uses curvature computed elsewhere (arrays #V long).
  SurfaceDomain(TriMesh mesh, const VertexCurvature& curvature);

  Box3 bounds() const override { return bounds_; }
  double area() const override { return area_; }
  std::vector<SpawnSite> spawnSites(size_t count, uint64_t seed) const override;
  void place(ParticleSet& particles, size_t i, const SpawnSite& site, Rng& rng) const override;
  void sampleFrames(const ParticleSet& particles, LocalFrames& frames) const override;
  void advance(ParticleSet& particles, float distance) const override;
  /// Geodesic patches about two radii across; a particle's label is its face's patch (Sec. IV-G).
  std::shared_ptr<const Sheets> sheets(float radius) const override;
  double surfaceDistance(const ParticleSet& particles, size_t i) const override;

  /// Walks from (face, u, v) `distance` world units along `direction` (tangent to the face).
  SurfaceWalk walk(int32_t face, float u, float v, Vec3f direction, float distance) const;
  /// World position of barycentric (u, v) in face f.
  Vec3f pointOn(int32_t f, float u, float v) const;

  /// The mesh.
  const TriMesh& mesh() const { return mesh_; }
  /// Its edge adjacency.
  const MeshTopology& topology() const { return topology_; }
  /// Per-vertex curvature.
  const VertexCurvature& curvature() const { return curvature_; }
  /// The smooth line field that fills umbilic and flat regions (solved on first use).
  const LineField& lineField() const;

 private:
  void init();

  TriMesh mesh_;
  MeshTopology topology_;
  VertexCurvature curvature_;
  Box3 bounds_;
  double area_ = 0;
  float flatCurvature_ = 0;
  // What the particle loops read, packed so that a face is one cache line and a vertex 48 bytes
  // (issue 19): a walk step reads only its face's record, frame sampling three vertex records.
  struct alignas(64) FaceRecord {
    Vec3f grad1, grad2;  ///< gradients of barycentric weights 1 and 2, 1/world units
    Vec3f normal;        ///< unit normal
    std::array<int32_t, 3> vertex;     ///< = mesh_.triangles[f]
    std::array<int32_t, 3> across;     ///< = topology_.across[f]
    std::array<int8_t, 3> acrossEdge;  ///< = topology_.acrossEdge[f]
  };
  struct VertexRecord {
    Vec3f position;
    Vec3f normal;                  ///< unit vertex normal (float copy of the curvature's)
    std::array<float, 6> tensor;   ///< second fundamental form: xx, xy, xz, yy, yz, zz
  };
  std::vector<FaceRecord> faces_;
  std::vector<VertexRecord> vertices_;

  mutable std::once_flag lineFieldOnce_;
  mutable LineField lineField_;
};

}  // namespace kinvis
