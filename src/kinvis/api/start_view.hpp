#pragma once
// What every job that draws starts from (docs/rendering.md "Views", docs/particles.md
// "Default count and size"): the input's default view with the camera spec applied, and the
// particle count and size the library's rule gives for that view when no count is given.
#include <string>

#include "kinvis/render/default_view.hpp"
#include "kinvis/api/input.hpp"

namespace kinvis {

/// Particle diameter when no size is given and the count is the user's, pixels.
constexpr float kDefaultParticleSize = 4;
/// Image size the defaults of `bake` are chosen for (play's default size), pixels.
constexpr int kBakeViewWidth = 1024, kBakeViewHeight = 768;

/// The view convention of a loaded input: meshes and builtins +Y up, oriented volumes
/// anatomical, other volume files +Z up.
ViewConvention viewConventionOf(const LoadedInput& input);
/// The input's default camera with the camera `spec` applied (ParameterError("camera", ...)).
Camera startCamera(const LoadedInput& input, const std::string& spec, float aspect);
/// When particles is 0 (not given): sets it, and particleSize when that is 0 too (not given),
/// from defaultParticles(domain area, view.worldPerPixel). A size still 0 afterwards becomes
/// kDefaultParticleSize. Returns the line that says what was chosen (empty when nothing was),
/// for log::info once the simulation is built: a bad option fails with its one line alone.
std::string applyParticleDefaults(size_t& particles, float& particleSize, const Domain& domain,
                                  const CameraView& view);

}  // namespace kinvis
