#include "surface_texture_options.hpp"

#include "schema_options.hpp"

namespace kinvis::app {

void addSurfaceTextureOptions(CLI::App& cmd, JobOptions& options, bool withSize) {
  addSchemaGroup(cmd, optionSpec("surface_texture").group, options,
                 withSize ? std::vector<std::string>{} : std::vector<std::string>{"texture_size"});
}

}  // namespace kinvis::app
