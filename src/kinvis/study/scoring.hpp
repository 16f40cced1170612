#pragma once
// When is a click correct? Default (the issue's rule): it falls in the basin of the true extremum,
// i.e. it is closer (in the ground plane) to the true extremum than to any other peak or valley.
// Alternatives: within a radius of it, or within K bump widths (sigma) of it.
#include <string>

#include "kinvis/study/study_datasets.hpp"

namespace kinvis {

/// Which task a click answers.
enum class StudyTask { Max, Min };

/// A correctness rule.
struct ScoringRule {
  enum class Kind { Basin, Radius, Sigma };
  Kind kind = Kind::Basin;
  double value = 0;  ///< Radius: world units; Sigma: multiples of the target bump's sigma

  /// "basin", "radius=R" or "sigma=K" (what parseScoringRule reads).
  std::string text() const;
};

/// Parses "basin", "radius=R" (R > 0 world units) or "sigma=K" (K > 0); InputError(option, ...).
ScoringRule parseScoringRule(const std::string& text, const std::string& option);

/// True when a click at ground point g answers `task` correctly on data set d.
bool isCorrectClick(const StudyDataset& d, StudyTask task, const GroundPoint& g,
                    const ScoringRule& rule);

}  // namespace kinvis
