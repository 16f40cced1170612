#pragma once
// The frame of a gallery clip: a caption band on top, the two halves (left without, right with)
// side by side, and under each half its label and the metrics of its own run.
#include <string>
#include <vector>

#include "kinvis/render/image.hpp"
#include "kinvis/study/plot.hpp"

namespace kinvis::app {

/// One piece of text under a half; `mark` colours it (0 plain, 1 a check that held, 2 one that
/// failed).
struct GalleryText {
  std::string text;
  int mark = 0;
};

/// What is written under one half: a label line, then the metric items two to a line.
struct GalleryHalfText {
  std::string label;
  std::vector<GalleryText> items;
};

/// Where things are in a frame of width x height pixels (the text scale grows with the width).
struct GalleryLayout {
  int width = 0, height = 0;  ///< whole frame, pixels
  int scale = 1;              ///< font pixel size, pixels
  int top = 0, bottom = 0;    ///< heights of the caption band and of the text band under the halves
  int leftWidth = 0, rightWidth = 0, halfHeight = 0;  ///< sizes of the two renders, pixels

  /// The layout of a width x height frame; throws InputError("--size", ...) when the halves
  /// would be too small to show anything.
  static GalleryLayout of(int width, int height);
};

/// Composes frames: the bands and text are drawn once, each frame copies the two renders in.
class GalleryFrame {
 public:
  /// A frame with `caption` above and the given text under each half.
  GalleryFrame(const GalleryLayout& layout, const std::string& caption, const GalleryHalfText& left,
               const GalleryHalfText& right);
  /// The frame with `left` and `right` (of the layout's half sizes) in place.
  const Image& compose(const Image& left, const Image& right);

 private:
  GalleryLayout layout_;
  RgbCanvas canvas_;
  Image frame_;
};

}  // namespace kinvis::app
