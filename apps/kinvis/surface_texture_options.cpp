#include "surface_texture_options.hpp"

#include "schema_options.hpp"

namespace kinvis::app {

void addSurfaceTextureOptions(CLI::App& cmd, SurfaceTextureSettings& cli, bool withSize) {
  addSchemaOption(cmd, "surface_texture", cli.spec);
  addSchemaOption(cmd, "texture_length", cli.length);
  addSchemaOption(cmd, "texture_density", cli.density);
  addSchemaOption(cmd, "texture_width", cli.width);
  addSchemaOption(cmd, "texture_strength", cli.strength);
  if (withSize) addSchemaOption(cmd, "texture_size", cli.size);
}

}  // namespace kinvis::app
