#pragma once
// What `kinvis gallery` writes besides the clips: metrics.json with every number and whether each
// clip's expected difference held, index.html and gallery.md laying the clips out with captions.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gallery_clips.hpp"

namespace kinvis::app {

/// What one clip measured, and its check.
struct GalleryResult {
  const GalleryClip* clip = nullptr;
  nlohmann::json left, right;  ///< metrics JSON of each half's final state; null without particles
  std::string leftCommand, rightCommand;  ///< the `kinvis render` line that repeats each half
  bool checked = false;                   ///< the clip has a metric to check
  bool held = true;                       ///< the expected difference held (true when not checked)
  std::string verdict;  ///< one line, e.g. "pcd_alignment 0.972 (with) > 0.641 (without) + 0.15"
};

/// Fills checked, held and verdict from the clip's metric and the two halves' numbers.
void checkGalleryResult(GalleryResult& result);

/// How the gallery was run, recorded on every page.
struct GalleryRun {
  std::string command;      ///< the command line
  std::string date;         ///< UTC, YYYY-MM-DD HH:MM
  nlohmann::json settings;  ///< size, frames, particles, ...
  double seconds = 0;       ///< wall time of the whole run
};

/// metrics.json: the run and, per clip, both halves' metrics and the check.
nlohmann::json galleryMetricsJson(const std::vector<GalleryResult>& results, const GalleryRun& run);
/// index.html: every clip as a looping video with its caption, description and numbers.
std::string galleryHtml(const std::vector<GalleryResult>& results, const GalleryRun& run);
/// gallery.md: the same as Markdown, the GIFs inline (for docs/).
std::string galleryMarkdown(const std::vector<GalleryResult>& results, const GalleryRun& run);

}  // namespace kinvis::app
