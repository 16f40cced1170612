#pragma once
// How a study image maps to the height field (Sec. VII: "a viewpoint directly above the surface
// viewing downward"). The camera is orthographic, looking down -z with image up = world +y, so a
// click maps to one (x, y) on the ground plane whatever the height there, and the static image and
// every video frame share this one map.
#include "kinvis/core/types.hpp"

namespace kinvis {

/// World point of the ground plane, (x, y) world units.
struct GroundPoint {
  double x = 0, y = 0;
};

/// Image point in pixels from the top-left corner of the image: px to the right, py down;
/// pixel (i, j) covers [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5).
struct PixelPoint {
  double px = 0, py = 0;
};

/// The orthographic top-down frame of every stimulus of a study.
struct StudyFraming {
  int width = 512, height = 512;  ///< image size, pixels
  double xMin = -1, xMax = 1;     ///< world x at the left / right image edge
  double yMin = -1, yMax = 1;     ///< world y at the bottom / top image edge

  /// x = xMin + px / width * (xMax - xMin); y = yMax - py / height * (yMax - yMin).
  GroundPoint groundFromPixel(const PixelPoint& p) const;
  /// The inverse of groundFromPixel.
  PixelPoint pixelFromGround(const GroundPoint& g) const;
};

/// A frame that shows the square [-size/2, size/2]^2 with `margin` (a fraction of size) on each
/// side, widened along one axis so world units are square on a width x height image.
StudyFraming frameSquare(double size, double margin, int width, int height);

}  // namespace kinvis
