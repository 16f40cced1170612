#include "kinvis/render/default_view.hpp"

#include "kinvis/core/error.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

namespace {

struct ViewName {
  const char* name;
  NamedView view;
};

// Azimuth 0 is +Z (YUp) or -Y (ZUp, Anatomical), azimuth 90 is +X in all three (orbitBasis).
constexpr ViewName kGeneric[] = {{"front", {0, 0}},  {"back", {180, 0}}, {"left", {-90, 0}},
                                 {"right", {90, 0}}, {"top", {0, 90}},   {"bottom", {0, -90}}};
// LPS: the patient's left is +X, so "left" (seen from the patient's left) is azimuth +90.
constexpr ViewName kAnatomical[] = {
    {"anterior", {0, 0}},  {"posterior", {180, 0}}, {"left", {90, 0}}, {"right", {-90, 0}},
    {"superior", {0, 90}}, {"inferior", {0, -90}},  {"front", {0, 0}}, {"back", {180, 0}},
    {"top", {0, 90}},      {"bottom", {0, -90}}};

template <size_t N>
std::optional<NamedView> lookUp(const ViewName (&table)[N], const std::string& name) {
  for (const ViewName& v : table)
    if (name == v.name) return v.view;
  return std::nullopt;
}

}  // namespace

const char* viewConventionName(ViewConvention convention) {
  switch (convention) {
    case ViewConvention::ZUp:
      return "z-up";
    case ViewConvention::Anatomical:
      return "anatomical";
    case ViewConvention::YUp:
      break;
  }
  return "y-up";
}

std::optional<ViewConvention> parseViewConvention(const std::string& name) {
  for (ViewConvention c : {ViewConvention::YUp, ViewConvention::ZUp, ViewConvention::Anatomical})
    if (name == viewConventionName(c)) return c;
  return std::nullopt;
}

ViewConvention viewConventionOf(const ScalarVolume* volume) {
  if (!volume || volume->source.rfind("builtin:", 0) == 0) return ViewConvention::YUp;
  return volume->oriented ? ViewConvention::Anatomical : ViewConvention::ZUp;
}

std::optional<NamedView> namedView(const std::string& name, ViewConvention convention) {
  if (convention == ViewConvention::Anatomical) return lookUp(kAnatomical, name);
  if (auto view = lookUp(kGeneric, name)) return view;
  if (lookUp(kAnatomical, name))
    throw ParameterError("camera", "",
                     "'" + name +
                         "' is an anatomical view, and this input has no orientation (NIfTI, "
                         "NRRD with a space, DICOM have one); use one of " +
                         namedViewList(convention));
  return std::nullopt;
}

std::string namedViewList(ViewConvention convention) {
  return convention == ViewConvention::Anatomical
             ? "anterior|posterior|left|right|superior|inferior|front|back|top|bottom"
             : "front|back|left|right|top|bottom";
}

Camera defaultCamera(const Box3& box, ViewConvention convention, float aspect) {
  Camera camera;
  if (convention != ViewConvention::YUp) camera.up = Vec3f(0, 0, 1);
  if (convention == ViewConvention::Anatomical) camera.azimuthDeg = 0, camera.elevationDeg = 0;
  camera.fitToBox(box, aspect);
  return camera;
}

Camera startCamera(const Box3& box, ViewConvention convention, float aspect,
                   const std::string& spec) {
  Camera camera = defaultCamera(box, convention, aspect);
  applyCameraSpec(camera, spec, box, aspect, convention);
  return camera;
}

}  // namespace kinvis
