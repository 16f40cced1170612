#pragma once
// Particles on the level sets of a scalar volume (Sec. IV-A, IV-D; DESIGN.md "VolumeDomain").
// Each particle keeps the isovalue it was born on; its direction is kept tangent with Eq. 1
// (D <- D - (G.D) G), it moves a constant 3-D distance and is projected back onto its own level
// set with Newton steps along the gradient. Where particles are born follows the particle transfer
// function by the coarea formula: density per volume ~ PTF(f) |grad f|, i.e. per unit level-set
// area ~ PTF(iso). Curvature comes from the Hessian projected on the tangent plane (Kindlmann 2003).
#include <memory>
#include <string>
#include <vector>

#include "kinvis/particles/domain.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/scalar_volume.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {

/// The Domain of a scalar volume and a particle transfer function.
class VolumeDomain : public Domain {
 public:
  /// Precomputes the derived fields and the spawn distribution. Throws InputError for an invalid
  /// volume, a budget the fields do not fit, or a PTF that selects no level set of the volume.
  VolumeDomain(const ScalarVolume& volume, ParticleTransferFunction ptf, const FieldOptions& fieldOptions = {});
  /// Reuses already computed fields (no gradient, Hessian or curvature work): only the spawn
  /// distribution of `ptf` is computed. `bounds` is the volume's world box; `source` names the
  /// volume in messages. Throws InputError for a PTF that selects no level set.
  VolumeDomain(std::shared_ptr<const VolumeFields> fields, ParticleTransferFunction ptf, const Box3& bounds,
               std::string source);
  /// The same volume with another PTF, sharing this domain's fields (a live PTF edit).
  std::shared_ptr<VolumeDomain> withPtf(ParticleTransferFunction ptf) const;

  Box3 bounds() const override { return bounds_; }
  /// Sum over PTF bands of the band's PTF-weighted mean level-set area, world units^2.
  double area() const override { return area_; }
  std::vector<SpawnSite> spawnSites(size_t count, uint64_t seed) const override;
  void place(ParticleSet& particles, size_t i, const SpawnSite& site, Rng& rng) const override;
  void sampleFrames(const ParticleSet& particles, LocalFrames& frames) const override;
  void advance(ParticleSet& particles, float distance) const override;
  /// Label = PTF band x 6 + the signed dominant axis of the gradient: different bands never touch,
  /// and neither do opposite gradient classes (the two sides of a thin fold). The class is the
  /// one advance/place stored in particles.v (volume particles have no barycentric v).
  std::shared_ptr<const Sheets> sheets(float radius) const override;
  /// Whether the PTF is > 0 at the particle's isovalue.
  bool admits(const ParticleSet& particles, size_t i) const override;
  /// |f(p) - iso| / |grad f(p)|, world units.
  double surfaceDistance(const ParticleSet& particles, size_t i) const override;

  /// Moves p along the gradient onto the level set f = iso (Newton); true when it ends within
  /// `tolerance` world units of it and inside the grid; *gradient (if given) gets grad f there.
  bool project(Vec3f& p, float iso, int maxIterations, float tolerance, Vec3f* gradient = nullptr) const;
  /// The precomputed fields.
  const VolumeFields& fields() const { return *fields_; }
  /// The precomputed fields, shared with every domain made by withPtf.
  const std::shared_ptr<const VolumeFields>& sharedFields() const { return fields_; }
  /// The particle transfer function.
  const ParticleTransferFunction& ptf() const { return ptf_; }
  /// Grid cells that can hold particles (PTF weight > 0).
  size_t spawnCellCount() const { return spawnCells_.size(); }

 private:
  bool insideGrid(const Vec3f& p) const;
  void buildSpawnDistribution();

  std::shared_ptr<const VolumeFields> fields_;
  std::string source_;
  ParticleTransferFunction ptf_;
  Box3 bounds_;
  double area_ = 0;
  float eps_ = 0;                     // curvature below which a direction is undefined
  std::vector<uint32_t> spawnCells_;  // linear index of the lower corner of each spawn cell
  std::vector<double> spawnCdf_;      // inclusive prefix sum of the cell weights
};

}  // namespace kinvis
