#pragma once
// The command-line options of the oriented surface texture (kinvis/api/surface_texture.hpp),
// shared by `render`, `view`, `gallery` and `bake`.
#include <CLI/CLI.hpp>

#include "kinvis/api/job_options.hpp"

namespace kinvis::app {

/// Adds --surface-texture, --texture-length, --texture-density, --texture-width,
/// --texture-strength and (when `withSize`) --texture-size to a command; they set
/// options.render.texture.
void addSurfaceTextureOptions(CLI::App& command, JobOptions& options, bool withSize = true);

}  // namespace kinvis::app
