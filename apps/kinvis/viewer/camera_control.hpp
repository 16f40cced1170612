#pragma once
// Turntable camera for the viewer (as in ParaView or MeshLab): drag to orbit about the up axis,
// pan in the view plane, wheel to zoom toward the target; reset and a few standard views.
// Near and far planes follow the rule `render --camera eye=...` uses, so a saved camera renders
// the same in batch mode.
#include <string>

#include "kinvis/render/default_view.hpp"

namespace kinvis::app {

/// The viewer's camera and how input moves it.
class CameraControl {
 public:
  /// Frames `box` from the default view of `convention`; `spec` is a --camera spec applied after
  /// fitting (may be empty).
  CameraControl(const Box3& box, const std::string& spec, float aspect,
                ViewConvention convention = ViewConvention::YUp);
  /// Back to the start view (the fitted box and the --camera spec) for this aspect.
  void reset(float aspect);
  /// Turns by a mouse drag of (dx, dy) pixels: 0.3 degrees per pixel.
  void orbit(float dxPixels, float dyPixels);
  /// Turns by angles in degrees (azimuth about up, elevation toward up).
  void orbitDegrees(float azimuth, float elevation);
  /// Moves target and eye in the view plane by (dx, dy) pixels of an image `heightPixels` tall.
  void pan(float dxPixels, float dyPixels, int heightPixels);
  /// Divides the distance to the target by `factor` (> 1 zooms in).
  void zoom(float factor);
  /// One of the standard views: a namedView of the convention (front, back, left, right, top,
  /// bottom; anatomical names on oriented volumes) or iso (the 3/4 view of meshes).
  /// Returns false for a name the convention does not know.
  bool standardView(const std::string& name);
  /// The matrices of the current camera for a width x height image.
  CameraView view(int width, int height) const;
  /// The current camera (eye, target, up, fov are what a preset records).
  const Camera& camera() const { return camera_; }

 private:
  void updatePlanes();

  Box3 box_;
  std::string spec_;
  ViewConvention convention_;
  Camera camera_;
};

/// Names accepted by CameraControl::standardView.
const char* const* standardViewNames(int& count);

}  // namespace kinvis::app
