#include "kinvis/study/framing.hpp"

namespace kinvis {

GroundPoint StudyFraming::groundFromPixel(const PixelPoint& p) const {
  return {xMin + p.px / width * (xMax - xMin), yMax - p.py / height * (yMax - yMin)};
}

PixelPoint StudyFraming::pixelFromGround(const GroundPoint& g) const {
  return {(g.x - xMin) / (xMax - xMin) * width, (yMax - g.y) / (yMax - yMin) * height};
}

StudyFraming frameSquare(double size, double margin, int width, int height) {
  StudyFraming f;
  f.width = width;
  f.height = height;
  double halfX = 0.5 * size * (1 + 2 * margin), halfY = halfX;
  const double aspect = double(width) / double(height);
  if (aspect >= 1)
    halfX *= aspect;
  else
    halfY /= aspect;
  f.xMin = -halfX;
  f.xMax = halfX;
  f.yMin = -halfY;
  f.yMax = halfY;
  return f;
}

}  // namespace kinvis
