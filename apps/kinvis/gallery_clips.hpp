#pragma once
// The clips of `kinvis gallery` (Sec. VI, "Demonstration"): each shows two runs side by side,
// left without and right with a rule or cue. A half is a `kinvis render` command line, so
// adding a clip is one entry in gallery_clips.cpp and every half can be reproduced by hand.
#include <string>
#include <vector>

namespace kinvis::app {

/// Which way a clip's checked metric must differ, right half (with) against left (without).
enum class GalleryExpect { None, Higher, Lower };

/// One half of a clip.
struct GalleryHalf {
  std::string label;      ///< shown under the half, e.g. "without: random motion"
  std::string args;       ///< `kinvis render` INPUT and options (no -o, --size, --frames)
  bool particles = true;  ///< false: the shape alone, as a still image shows it (nothing simulated)
};

/// One clip: its two halves and the metric that must differ between them.
struct GalleryClip {
  std::string name;     ///< file stem (NAME.mp4, NAME.gif) and the --only name
  std::string caption;  ///< one line drawn above the frame
  std::string about;    ///< what the clip shows, a few sentences for the pages
  GalleryHalf left, right;
  std::string metric;  ///< key of the checked metric in metrics.json ("" = shown, not checked)
  GalleryExpect expect = GalleryExpect::None;
  double margin = 0;  ///< the right half must beat the left by at least this much
};

/// The clips in page order.
const std::vector<GalleryClip>& galleryClips();

/// Paper clips the gallery cannot show yet, one line each for the help and the pages.
const std::vector<std::string>& galleryMissingClips();

/// Keys of the metrics shown under each half, with their short labels for the frame.
const std::vector<std::pair<std::string, std::string>>& galleryMetricLabels();

}  // namespace kinvis::app
