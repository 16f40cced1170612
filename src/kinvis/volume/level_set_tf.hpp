#pragma once
// The rendering TF kinvis draws a volume with when the user chose level sets (--iso, --ptf or the
// isovalue chosen from the data) but no --tf (issue 14, docs/volumes.md "Default transfer
// function"): transparent away from the level sets, a translucent shell at each one, as in the
// paper's Fig. 1-2, and a faint context inside the outermost one. Widths follow the data: a shell
// is a fixed number of voxels thick whatever the scanner's units or contrast.
#include <utility>
#include <vector>

#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/transfer_function.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {

/// How the level-set TF looks.
struct LevelSetTfOptions {
  float shellHalfWidthVoxels = 1.0f;  ///< half-thickness of each shell, smallest spacings
  float shellOpacity = 0.30f;         ///< peak opacity per smallest spacing (about the opacity of one head-on crossing)
  float contextOpacity = 0.0015f;     ///< opacity per smallest spacing inside the outermost shell
};

/// What the grid says about one level set of the reconstructed field.
struct LevelSetCrossing {
  size_t voxels = 0;          ///< samples next to a crossing of the level set (about its area in voxels)
  double medianGradient = 0;  ///< median |grad f| there, per world unit (0 when nothing crosses)
};
/// Finds where the grid crosses f = iso (large grids are read on a sparser lattice; counts are
/// scaled back to the whole grid).
LevelSetCrossing levelSetCrossing(const VolumeFields& fields, double iso);

/// The level-set TF for `ptf` on `fields` (absolute scalars). `valueRange` is the range the TF
/// will be resolved on; `background` the value outside the object (e.g. the median of the
/// volume's border samples), which says on which side of the level sets the context lies.
TransferFunction levelSetTf(const VolumeFields& fields, const ParticleTransferFunction& ptf,
                            std::pair<double, double> valueRange, double background,
                            const LevelSetTfOptions& options = {});

/// Median of the samples on the six faces of the grid: the value "outside" a scanned object.
double borderMedian(const ScalarVolume& volume);

}  // namespace kinvis
