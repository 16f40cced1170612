#pragma once
// The view a dataset is first seen from, and the named views of `--camera` (docs/rendering.md
// "Views"): meshes and builtins with +Y up, volume files with the slice axis (+Z) up, volumes with
// an anatomical orientation from the anterior with superior up, as 3D Slicer shows them.
#include <optional>
#include <string>

#include "kinvis/render/camera.hpp"

namespace kinvis {

struct ScalarVolume;

/// "y-up", "z-up" or "anatomical" (what a bake manifest records).
const char* viewConventionName(ViewConvention convention);
/// The convention of viewConventionName's `name`; nullopt for any other text.
std::optional<ViewConvention> parseViewConvention(const std::string& name);
/// The convention of a dataset: a mesh (volume null) or a builtin volume -> YUp, a volume with
/// an anatomical orientation -> Anatomical, any other volume file -> ZUp.
ViewConvention viewConventionOf(const ScalarVolume* volume);

/// The orbit angles of a named view, degrees (Camera::azimuthDeg / elevationDeg about the
/// convention's up).
struct NamedView {
  float azimuthDeg = 0;
  float elevationDeg = 0;
};
/// The view `name` means under `convention`: front back left right top bottom for every
/// convention (left = seen from -X), and for Anatomical also anterior posterior superior
/// inferior, with left/right the patient's (left = seen from +X in LPS). nullopt for a word that
/// is no view name; ParameterError("camera", ...) for an anatomical name on data without an
/// orientation.
std::optional<NamedView> namedView(const std::string& name, ViewConvention convention);
/// The names namedView knows under `convention`, '|'-separated (for messages and help).
std::string namedViewList(ViewConvention convention);

/// The camera a dataset is first seen with: the convention's up and start angles (YUp and ZUp:
/// azimuth 30, elevation 20; Anatomical: straight from the anterior), fitted to `box` (world)
/// for an image of aspect width / height.
Camera defaultCamera(const Box3& box, ViewConvention convention, float aspect);
/// defaultCamera, then the --camera `spec` (applyCameraSpec; its names follow `convention`).
Camera startCamera(const Box3& box, ViewConvention convention, float aspect,
                   const std::string& spec);

}  // namespace kinvis
