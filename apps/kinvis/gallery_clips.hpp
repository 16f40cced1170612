#pragma once
// The clips of `kinvis gallery` (Sec. VI, "Demonstration"): each shows two runs side by side,
// left without and right with a rule or cue. A half is an input and job options set through the
// library's setter (kinvis/api/job_options.hpp), printed as the `kinvis render` command line that
// repeats it, so adding a clip is one entry in gallery_clips.cpp and every half can be
// reproduced by hand.
#include <string>
#include <vector>

#include "kinvis/api/job_options.hpp"

namespace kinvis::app {

/// Which way a clip's checked metric must differ, right half (with) against left (without).
enum class GalleryExpect { None, Higher, Lower };

/// One half of a clip.
struct GalleryHalf {
  std::string label;      ///< shown under the half, e.g. "without: random motion"
  std::string input;                ///< the `kinvis render` INPUT
  std::vector<OptionText> options;  ///< job options by API name (no particles, seed, frames, size)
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

/// What the gallery sets in every half: the budget, seed, frames and the half's size in pixels.
struct GallerySettings {
  size_t particles = 4000;
  uint64_t seed = 1;
  int frames = 90;
  int width = 480, height = 480;
};

/// The options of one half: direction colouring, the half's own options, then the gallery's.
JobOptions galleryHalfOptions(const GalleryHalf& half, const GallerySettings& settings);
/// The options the gallery gives every half (particles, seed, frames, size), as text.
std::vector<OptionText> galleryHalfOverrides(const GallerySettings& settings);
/// The `kinvis render` command line that repeats a half (the same options in the schema's
/// spelling, -o HALF.mp4).
std::string galleryHalfCommand(const GalleryHalf& half, const GallerySettings& settings);

/// Paper clips the gallery cannot show yet, one line each for the help and the pages.
const std::vector<std::string>& galleryMissingClips();

/// Keys of the metrics shown under each half, with their short labels for the frame.
const std::vector<std::pair<std::string, std::string>>& galleryMetricLabels();

}  // namespace kinvis::app
