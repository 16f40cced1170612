#include "viewer/camera_control.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "kinvis/core/error.hpp"

namespace kinvis::app {

namespace {
const char* const kViews[] = {"front", "back", "left", "right", "top", "bottom", "iso"};
}

const char* const* standardViewNames(int& count) {
  count = int(std::size(kViews));
  return kViews;
}

CameraControl::CameraControl(const Box3& box, const std::string& spec, float aspect,
                             ViewConvention convention)
    : box_(box), spec_(spec), convention_(convention) {
  reset(aspect);
}

void CameraControl::reset(float aspect) {
  camera_ = startCamera(box_, convention_, aspect, spec_);
  updatePlanes();
}

void CameraControl::orbitDegrees(float azimuth, float elevation) {
  camera_.azimuthDeg = std::remainder(camera_.azimuthDeg + azimuth, 360.0f);
  camera_.elevationDeg = std::clamp(camera_.elevationDeg + elevation, -89.5f, 89.5f);
  updatePlanes();
}

void CameraControl::orbit(float dxPixels, float dyPixels) {
  orbitDegrees(-0.3f * dxPixels, 0.3f * dyPixels);
}

void CameraControl::pan(float dxPixels, float dyPixels, int heightPixels) {
  const CameraView v = camera_.view(std::max(heightPixels, 1), std::max(heightPixels, 1));
  const Vec3f side = v.viewFromWorld.block<1, 3>(0, 0).transpose();
  const Vec3f up = v.viewFromWorld.block<1, 3>(1, 0).transpose();
  // The point under the cursor stays under it: one pixel is worldPerPixel at the target.
  camera_.target += v.worldPerPixel * (-dxPixels * side + dyPixels * up);
  updatePlanes();
}

void CameraControl::zoom(float factor) {
  if (!(factor > 0)) return;
  const float radius = box_.empty() ? 1.0f : std::max(0.5f * box_.diagonal(), 1e-6f);
  camera_.distance = std::clamp(camera_.distance / factor, 0.02f * radius, 50.0f * radius);
  updatePlanes();
}

bool CameraControl::standardView(const std::string& name) {
  NamedView view{30, 20};
  if (name != "iso") {
    std::optional<NamedView> named;
    try {
      named = namedView(name, convention_);
    } catch (const InputError&) {  // an anatomical name on data without an orientation
    }
    if (!named) return false;
    view = *named;
  }
  camera_.azimuthDeg = view.azimuthDeg;
  camera_.elevationDeg = std::clamp(view.elevationDeg, -89.5f, 89.5f);  // as orbiting allows
  updatePlanes();
  return true;
}

void CameraControl::updatePlanes() {
  // As applyCameraSpec does for eye=...: the far plane just behind the box, near from it.
  const float radius = box_.empty() ? 1.0f : 0.5f * box_.diagonal();
  const Vec3f centre = box_.empty() ? camera_.target : box_.center();
  const float far = (camera_.eye() - centre).norm() + 1.5f * radius;
  camera_.farPlane = far;
  camera_.nearPlane = std::max(0.001f * far, far - 3.0f * radius);
}

CameraView CameraControl::view(int width, int height) const {
  return camera_.view(width, height);
}

}  // namespace kinvis::app
