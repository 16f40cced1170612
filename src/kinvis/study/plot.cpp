#include "kinvis/study/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kinvis {

RgbCanvas::RgbCanvas(int w, int h, Rgb8 background)
    : width(w), height(h), rgb(size_t(w) * size_t(h) * 3) {
  fillRect(0, 0, w, h, background);
}

Rgb8 RgbCanvas::at(int x, int y) const {
  const uint8_t* p = &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3];
  return {p[0], p[1], p[2]};
}

void RgbCanvas::fillRect(int x0, int y0, int x1, int y1, Rgb8 color) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, width), y1 = std::min(y1, height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      uint8_t* p = &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3];
      p[0] = color.r, p[1] = color.g, p[2] = color.b;
    }
}

namespace {
// Condition colours (kinetic orange, static blue when in the paper's order), then more.
const Rgb8 kPalette[] = {
    {222, 110, 36}, {58, 108, 196}, {64, 160, 90}, {150, 80, 170}, {120, 120, 120}};
const Rgb8 kInk{30, 30, 34}, kGrid{215, 215, 220}, kPaper{255, 255, 255}, kDot{20, 20, 20};

Rgb8 conditionColor(const StudyAnalysis& a, size_t c) {
  // Keep kinetic orange and static blue whatever their order in the manifest.
  if (a.conditions[c] == "kinetic") return kPalette[0];
  if (a.conditions[c] == "static") return kPalette[1];
  return kPalette[2 + c % 3];
}
}  // namespace

AccuracyPlot plotAccuracy(const StudyAnalysis& a, int width, int height) {
  AccuracyPlot plot;
  plot.canvas = RgbCanvas(width, height, kPaper);
  RgbCanvas& cv = plot.canvas;
  const int left = 52, right = width - 16, top = 56, bottom = height - 40;
  plot.baselineY = bottom;
  plot.fullY = top;
  auto yOf = [&](double share) { return bottom - int(std::lround(share * (bottom - top))); };

  const std::string title = "Share correct by condition (" + a.rule.text() + ")";
  cv.drawText((width - RgbCanvas::textWidth(title, 2)) / 2, 10, title, kInk, 2);
  for (int k = 0; k <= 4; ++k) {
    const int y = yOf(k * 0.25);
    cv.fillRect(left, y, right, y + 1, kGrid);
    const std::string label = std::to_string(k * 25) + "%";
    cv.drawText(left - 6 - RgbCanvas::textWidth(label), y - 3, label, kInk);
  }
  cv.fillRect(left, top, left + 1, bottom + 1, kInk);
  cv.fillRect(left, bottom, right, bottom + 1, kInk);

  const size_t nc = a.conditions.size();
  const int groupWidth = (right - left) / 3;
  const int barWidth = std::max(2, int(0.7 * groupWidth / double(std::max<size_t>(nc, 1))));
  const char* groupNames[3] = {"Find Max", "Find Min", "Combined"};
  for (int t = 0; t < 3; ++t) {
    const int gx = left + t * groupWidth;
    const int barsX = gx + (groupWidth - barWidth * int(nc)) / 2;
    cv.drawText(gx + (groupWidth - RgbCanvas::textWidth(groupNames[t])) / 2, bottom + 8,
                groupNames[t], kInk);
    for (size_t c = 0; c < nc; ++c) {
      const TaskCounts& counts = a.byCondition[c];
      if (counts.total[t] == 0) continue;
      PlotBar bar;
      bar.condition = int(c);
      bar.task = t;
      bar.share = counts.share(t);
      bar.color = conditionColor(a, c);
      bar.x0 = barsX + int(c) * barWidth + 1;
      bar.x1 = barsX + (int(c) + 1) * barWidth - 1;
      bar.y0 = yOf(bar.share);
      bar.y1 = bottom;
      cv.fillRect(bar.x0, bar.y0, bar.x1, bar.y1, bar.color);
      char label[16];
      std::snprintf(label, sizeof label, "%.0f%%", 100 * bar.share);
      cv.drawText((bar.x0 + bar.x1 - RgbCanvas::textWidth(label)) / 2, bar.y0 - 10, label, kInk);
      if (t == 2)  // each data set's combined share, spread across the bar
        for (size_t d = 0; d < a.byDataset.size(); ++d) {
          const TaskCounts& k = a.byDataset[d][c];
          if (k.total[2] == 0) continue;
          const int x =
              bar.x0 + 3 + int((bar.x1 - bar.x0 - 6) * (d + 0.5) / double(a.byDataset.size()));
          const int y = yOf(k.share(2));
          cv.fillRect(x - 1, y - 1, x + 2, y + 2, kDot);
        }
      plot.bars.push_back(bar);
    }
  }
  // Legend, top right under the title.
  int lx = right;
  for (size_t c = nc; c-- > 0;) {
    lx -= RgbCanvas::textWidth(a.conditions[c]) + 22;
    cv.fillRect(lx, 30, lx + 10, 40, conditionColor(a, c));
    cv.drawText(lx + 14, 32, a.conditions[c], kInk);
  }
  return plot;
}

}  // namespace kinvis
