#pragma once
// Builtin scalar volumes (no file-format library): the paper-like data sets orbital (an
// electron-probability-like field with several lobes, like neghip), jet (a fuel-injection-like
// plume) and blobs (a sum of Gaussians), and analytic implicit fields with known curvature for
// tests: sphere-field (f = distance to the centre) and torus-field (f = distance to the core circle,
// so the level set f = r is a torus of major radius R and minor radius r, axis z).
// All live in world units on a cube [-1, 1]^3 (jet: [-1, 1]^2 x [0, 3]); suggestedIso is a good
// level set to show.
#include <functional>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// Names makeBuiltinVolume accepts: orbital, jet, blobs, sphere-field, torus-field,
/// capsule-field.
const std::vector<std::string>& builtinVolumeNames();

/// True when name is one of builtinVolumeNames().
bool isBuiltinVolumeName(const std::string& name);

/// Builds the builtin volume spec.name; unknown names, unknown keys and out-of-range values throw
/// InputError. Keys: orbital n=64; jet n=64 (x, y; z has 3n/2 samples) seed=1; blobs n=64
/// count=8 seed=1; sphere-field n=64 R=0.6; torus-field n=64 R=0.55 r=0.25.
ScalarVolume makeBuiltinVolume(const BuiltinSpec& spec);

/// Samples field(world position) on a grid of dims samples with the given spacing and origin
/// (world = origin + index * spacing); `source` names it in messages.
ScalarVolume sampleVolume(const std::function<double(const Vec3d&)>& field, const Vec3i& dims,
                          const Vec3d& spacing, const Vec3d& origin, const std::string& source);

}  // namespace kinvis
