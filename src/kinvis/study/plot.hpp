#pragma once
// A tiny rasterizer for the analysis plot (no plotting library): filled rectangles and a 5x7
// bitmap font, enough for a grouped bar chart of accuracy by condition and task.
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/study/analysis.hpp"

namespace kinvis {

/// 8-bit RGB colour.
struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb8&) const = default;
};

/// width x height RGB pixels, 3 bytes each, rows top to bottom (the layout of render's Image).
struct RgbCanvas {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;

  /// A canvas filled with `background`.
  RgbCanvas(int w, int h, Rgb8 background);
  /// Pixel (x, y), y = 0 the top row.
  Rgb8 at(int x, int y) const;
  /// Fills [x0, x1) x [y0, y1), clipped to the canvas.
  void fillRect(int x0, int y0, int x1, int y1, Rgb8 color);
  /// Draws text with its top-left at (x, y), each font pixel `scale` x `scale` (letters are
  /// drawn upper-case); returns the width drawn, pixels.
  int drawText(int x, int y, const std::string& text, Rgb8 color, int scale = 1);
  /// Width text would take, pixels.
  static int textWidth(const std::string& text, int scale = 1);
};

/// One bar of the accuracy plot, for callers (and tests) that want the geometry.
struct PlotBar {
  int condition = 0, task = 0;         ///< task 0 max, 1 min, 2 combined
  double share = 0;                    ///< correct / answers
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;  ///< pixels; y1 is the baseline (0%), y0 the top
  Rgb8 color;
};

/// The plot and its bars.
struct AccuracyPlot {
  RgbCanvas canvas{1, 1, {}};
  std::vector<PlotBar> bars;
  int baselineY = 0, fullY = 0;  ///< pixel rows of 0% and 100%
};

/// Grouped bars (Find Max, Find Min, Combined) of the share correct per condition, with the
/// value above each bar, each data set's combined share as a dot over the Combined bars, a 0-100%
/// axis and a legend.
AccuracyPlot plotAccuracy(const StudyAnalysis& analysis, int width = 640, int height = 400);

}  // namespace kinvis
