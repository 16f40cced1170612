#pragma once
// Particles on the level sets of a scalar volume (Sec. IV-A, IV-D; DESIGN.md "VolumeDomain").
// Each particle keeps the isovalue it was born on; its direction is kept tangent with Eq. 1
// (D <- D - (G.D) G), it moves a constant 3-D distance and is projected back onto its own level
// set with Newton steps along the gradient. Where particles are born follows the particle transfer
// function by the coarea formula: density per volume ~ PTF(f) |grad f|, i.e. per unit level-set
// area ~ PTF(iso). Curvature comes from the Hessian projected on the tangent plane (Kindlmann 2003).
// An owned box (one MPI rank's piece of a larger volume, docs/paraview.md) limits where particles
// are born and move; the samples outside it (ghost layers) still shape the fields inside.
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/particles/domain.hpp"
#include "kinvis/particles/level_set_line_field.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/scalar_volume.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {

/// The Domain of a scalar volume and a particle transfer function.
class VolumeDomain : public Domain {
 public:
  /// Computes the derived fields near the PTF's level sets and the spawn distribution. `owned` (world units) is the box
  /// particles are born and move in; nullopt = the whole grid. Throws InputError for an invalid
  /// volume, a budget the fields do not fit, an owned box that misses the grid, or a PTF that
  /// selects no level set in the owned part of the volume.
  VolumeDomain(const ScalarVolume& volume, ParticleTransferFunction ptf, const FieldOptions& fieldOptions = {},
               std::optional<Box3> owned = std::nullopt);
  /// The same, sharing the volume (the fields read its samples when they compute a brick).
  VolumeDomain(std::shared_ptr<const ScalarVolume> volume, ParticleTransferFunction ptf,
               const FieldOptions& fieldOptions = {}, std::optional<Box3> owned = std::nullopt);
  /// Reuses already computed fields (no gradient, Hessian or curvature work): only the spawn
  /// distribution of `ptf` is computed. `bounds` is the volume's world box, `owned` as above;
  /// `source` names the volume in messages. Throws InputError for a PTF that selects no level set.
  VolumeDomain(std::shared_ptr<const VolumeFields> fields, ParticleTransferFunction ptf, const Box3& bounds,
               std::string source, std::optional<Box3> owned = std::nullopt);
  /// The same volume with another PTF, sharing this domain's fields (a live PTF edit).
  std::shared_ptr<VolumeDomain> withPtf(ParticleTransferFunction ptf) const;

  /// The volume's world box, or its part in the owned box.
  Box3 bounds() const override;
  /// The owned box particles are born and move in (world units); nullopt = the whole grid.
  const std::optional<Box3>& owned() const { return owned_; }
  /// Sum over PTF bands of the band's PTF-weighted mean level-set area in the owned box, world
  /// units^2 (cells cut by the box count by the share of their world box inside it).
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
  /// `tolerance` world units of it and inside the grid and the owned box; *gradient (if given) gets grad f there.
  bool project(Vec3f& p, float iso, int maxIterations, float tolerance, Vec3f* gradient = nullptr) const;
  /// The precomputed fields.
  const VolumeFields& fields() const { return *fields_; }
  /// The precomputed fields, shared with every domain made by withPtf.
  const std::shared_ptr<const VolumeFields>& sharedFields() const { return fields_; }
  /// The particle transfer function.
  const ParticleTransferFunction& ptf() const { return ptf_; }
  /// The smooth line field that fills umbilic and flat regions of the level sets (built on first
  /// use, under std::call_once: a shared domain stays race-free).
  const GridLineField& lineField() const;
  /// Grid cells that can hold particles (PTF weight > 0).
  size_t spawnCellCount() const { return spawnCells_.size(); }

 private:
  /// Inside the grid and the owned box: where particles may be.
  bool insideDomain(const Vec3f& p) const;
  /// The share of grid cell (i, j, k)'s world box inside the owned box (1 without one).
  double ownedShare(int i, int j, int k) const;
  void buildSpawnDistribution();

  std::shared_ptr<const VolumeFields> fields_;
  std::string source_;
  ParticleTransferFunction ptf_;
  Box3 bounds_;
  std::optional<Box3> owned_;
  double area_ = 0;
  float eps_ = 0;                     // curvature below which a direction is undefined
  std::vector<uint32_t> spawnCells_;  // linear index of the lower corner of each spawn cell
  std::vector<double> spawnCdf_;      // inclusive prefix sum of the cell weights
  mutable std::once_flag lineFieldOnce_;
  mutable GridLineField lineField_;
};

}  // namespace kinvis
