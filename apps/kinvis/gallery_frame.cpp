#include "gallery_frame.hpp"

#include <algorithm>
#include <cstring>

#include "kinvis/core/error.hpp"

namespace kinvis::app {

namespace {
const Rgb8 kBand{18, 19, 23}, kText{225, 225, 225}, kCaption{255, 214, 140};
const Rgb8 kHeld{120, 220, 120}, kFailed{245, 95, 85}, kRule{60, 62, 70};

int lineHeight(int scale) {
  return 10 * scale;
}

/// `text` cut to what fits in `pixels` at `scale`.
std::string fit(const std::string& text, int pixels, int scale) {
  const size_t chars = size_t(std::max(0, pixels / (6 * scale)));
  return text.size() <= chars ? text : text.substr(0, chars);
}

/// A "LABEL VALUE" item cut to fit, shortening the label so the value stays whole.
std::string fitItem(const std::string& text, int pixels, int scale) {
  const size_t chars = size_t(std::max(0, pixels / (6 * scale)));
  const size_t space = text.rfind(' ');
  if (text.size() <= chars || space == std::string::npos || text.size() - space >= chars)
    return fit(text, pixels, scale);
  return text.substr(0, chars - (text.size() - space)) + text.substr(space);
}

void drawHalfText(RgbCanvas& canvas, const GalleryLayout& l, int x0, int width,
                  const GalleryHalfText& text) {
  const int s = l.scale, pad = 3 * s;
  int y = l.top + l.halfHeight + pad;
  canvas.drawText(x0 + pad, y, fit(text.label, width - 2 * pad, s), kCaption, s);
  const int column = (width - 2 * pad) / 2;
  for (size_t i = 0; i < text.items.size(); ++i) {
    if (i % 2 == 0) y += lineHeight(s);
    const GalleryText& item = text.items[i];
    const Rgb8 color = item.mark == 1 ? kHeld : item.mark == 2 ? kFailed : kText;
    canvas.drawText(x0 + pad + int(i % 2) * column, y, fitItem(item.text, column - s, s), color, s);
  }
}
}  // namespace

GalleryLayout GalleryLayout::of(int width, int height) {
  GalleryLayout l;
  l.width = width, l.height = height;
  l.scale = width >= 800 ? 2 : 1;
  l.top = 13 * l.scale;
  l.bottom = 3 * lineHeight(l.scale) + 4 * l.scale;  // label and two lines of metrics
  l.leftWidth = width / 2, l.rightWidth = width - width / 2;
  l.halfHeight = height - l.top - l.bottom;
  if (l.halfHeight < 16 || l.leftWidth < 16)
    throw InputError("--size", "",
                     std::to_string(width) + "x" + std::to_string(height) +
                         " leaves no room for the two halves under the captions; "
                         "use at least 64x" +
                         std::to_string(l.top + l.bottom + 16));
  return l;
}

GalleryFrame::GalleryFrame(const GalleryLayout& layout, const std::string& caption,
                           const GalleryHalfText& left, const GalleryHalfText& right)
    : layout_(layout), canvas_(layout.width, layout.height, kBand) {
  const int s = layout.scale;
  canvas_.drawText(3 * s, 3 * s, fit(caption, layout.width - 6 * s, s), kText, s);
  drawHalfText(canvas_, layout, 0, layout.leftWidth, left);
  drawHalfText(canvas_, layout, layout.leftWidth, layout.rightWidth, right);
  // A thin line between the halves' text, so each column reads as belonging to its half.
  canvas_.fillRect(layout.leftWidth, layout.top + layout.halfHeight, layout.leftWidth + 1,
                   layout.height, kRule);
  frame_.width = layout.width, frame_.height = layout.height;
  frame_.rgb = canvas_.rgb;
}

const Image& GalleryFrame::compose(const Image& left, const Image& right) {
  const GalleryLayout& l = layout_;
  KINVIS_CHECK(left.width == l.leftWidth && right.width == l.rightWidth &&
                   left.height == l.halfHeight && right.height == l.halfHeight,
               "half render sizes differ from the gallery layout");
  const size_t rowBytes = size_t(l.width) * 3;
  for (int y = 0; y < l.halfHeight; ++y) {
    uint8_t* row = &frame_.rgb[size_t(l.top + y) * rowBytes];
    std::memcpy(row, &left.rgb[size_t(y) * size_t(l.leftWidth) * 3], size_t(l.leftWidth) * 3);
    std::memcpy(row + size_t(l.leftWidth) * 3, &right.rgb[size_t(y) * size_t(l.rightWidth) * 3],
                size_t(l.rightWidth) * 3);
  }
  return frame_;
}

}  // namespace kinvis::app
