#pragma once
// Perspective orbit camera (DESIGN.md "Renderer"): auto-fit to a bounding box, azimuth/elevation/
// distance or eye/target/up, and an orbit over a sequence. Plain math, no OpenGL.
#include <string>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// Everything a pass needs about the view of one frame.
struct CameraView {
  Mat4f viewFromWorld;      ///< rigid transform, camera looks down -z
  Mat4f clipFromView;       ///< perspective projection (GL conventions, depth -1..1)
  Vec3f eye;                ///< camera position, world
  Vec3f lightDirView;       ///< unit vector toward the key light, view frame (moves with the camera)
  Vec3f lightDirWorld;      ///< the same in the world frame
  float worldPerPixel;      ///< world size of a pixel at the target distance
  int width, height;        ///< image size, pixels
  /// clipFromView * viewFromWorld.
  Mat4f clipFromWorld() const { return clipFromView * viewFromWorld; }
};

/// An orbit camera around `target`; angles in degrees, distance in world units.
struct Camera {
  Vec3f target{0, 0, 0};
  float distance = 3;
  float azimuthDeg = 30;    ///< about `up`, 0 = looking from +z (up = y) or -y (up = z)
  float elevationDeg = 20;  ///< above the plane perpendicular to `up`
  float fovyDeg = 30;       ///< vertical field of view
  Vec3f up{0, 1, 0};        ///< world up, unit
  float nearPlane = 0.01f, farPlane = 100;

  /// Camera position, world.
  Vec3f eye() const;
  /// Centres on `box` at the given azimuth/elevation and moves back until it fits the image
  /// (aspect = width / height) with a small margin, times `distanceScale`; sets near/far.
  void fitToBox(const Box3& box, float aspect, float distanceScale = 1.0f);
  /// Places the camera at `eye` looking at `target`, keeping orbit parameters consistent.
  void lookAt(const Vec3f& eye, const Vec3f& target, const Vec3f& up);
  /// The matrices for an image of width x height pixels.
  CameraView view(int width, int height) const;
};

/// How a dataset's axes face the viewer: its default view and what the view names mean
/// (default_view.hpp, docs/rendering.md "Views").
enum class ViewConvention {
  YUp,         ///< meshes and builtins: +Y up, front = seen from +Z
  ZUp,         ///< volume files without an orientation: +Z (slice axis) up, front = from -Y
  Anatomical,  ///< oriented volumes, world LPS: +Z (superior) up, anterior = from -Y
};

/// Applies a --camera spec to a camera already fitted to `box`: comma list of a view name
/// (namedView under `convention`: front, back, left, right, top, bottom; anatomical names for
/// oriented volumes), az=DEG, el=DEG (given with a name, they replace its angles), dist=SCALE
/// (times the fit distance), fov=DEG, up=X,Y,Z, or eye=X,Y,Z with target=X,Y,Z.
/// Throws ParameterError("camera", ...) for anything else.
void applyCameraSpec(Camera& camera, const std::string& spec, const Box3& box, float aspect,
                     ViewConvention convention = ViewConvention::YUp);

}  // namespace kinvis
