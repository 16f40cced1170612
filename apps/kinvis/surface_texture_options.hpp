#pragma once
// The command-line options of the oriented surface texture (kinvis/api/surface_texture.hpp),
// shared by `render`, `view`, `gallery` and `bake`.
#include <CLI/CLI.hpp>

#include "kinvis/api/surface_texture.hpp"

namespace kinvis::app {

/// Adds --surface-texture, --texture-length, --texture-density, --texture-width,
/// --texture-strength and (when `withSize`) --texture-size to a command.
void addSurfaceTextureOptions(CLI::App& command, SurfaceTextureSettings& settings, bool withSize = true);

}  // namespace kinvis::app
