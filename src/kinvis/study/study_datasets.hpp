#pragma once
// The data sets of the depth study (Sec. VII): builtin height fields with several random peaks
// and valleys, the tallest peak and the deepest valley at least twice as high / deep as every
// other one, with their true positions measured on the surface itself.
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/study/framing.hpp"

namespace kinvis {

/// Shape of the generated height fields (the keys of builtin:heightfield).
struct StudyDatasetOptions {
  int peaks = 3;         ///< peaks per data set, the tallest included
  int valleys = 3;       ///< valleys per data set, the deepest included
  double height = 0.25;  ///< height of the tallest peak, world units (the square is 2 wide)
  int meshN = 128;       ///< grid cells per side of the rendered mesh
};

/// A local extremum of the surface found on a sampling grid.
struct SurfaceExtremum {
  GroundPoint at;
  double z = 0;  ///< world units
};

/// One study data set and its ground truth.
struct StudyDataset {
  std::string id;        ///< "d01", "d02", ... or "practice"
  std::string spec;      ///< the builtin:heightfield spec that rebuilds its mesh
  HeightfieldInfo info;  ///< bumps; bumps[0] the tallest peak, bumps[1] the deepest valley
  SurfaceExtremum max;   ///< the highest point (closest to a viewer above), refined on the surface
  SurfaceExtremum min;   ///< the lowest point (farthest from the viewer)
  double peakRatio = 0;  ///< second-highest local maximum / highest (the 2x rule: <= 0.5)
  double valleyRatio = 0;  ///< second-deepest local minimum / deepest (the 2x rule: <= 0.5)
};

/// Local maxima and minima of the surface on an (n+1) x (n+1) grid over the square, strict
/// against all 8 neighbours, border excluded.
void findSurfaceExtrema(const HeightfieldInfo& info, int n, std::vector<SurfaceExtremum>& maxima,
                        std::vector<SurfaceExtremum>& minima);

/// Builds one data set from a builtin:heightfield seed, measures its extremes and checks the
/// 2x rule (an internal error if the builtin ever breaks it).
StudyDataset makeStudyDataset(const std::string& id, uint64_t heightfieldSeed,
                              const StudyDatasetOptions& options);

/// `count` data sets d01..dNN for a study seed; the same seed gives the same data sets.
std::vector<StudyDataset> makeStudyDatasets(int count, uint64_t seed,
                                            const StudyDatasetOptions& options);

/// The practice data set of a study seed (never one of the study's data sets).
StudyDataset makePracticeDataset(uint64_t seed, const StudyDatasetOptions& options);

}  // namespace kinvis
