#include "kinvis/api/surface_texture.hpp"

#include "kinvis/api/option_schema.hpp"

#include <cstdio>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"

namespace kinvis {

const std::vector<std::string>& surfaceTextureChoices() { return optionSpec("surface_texture").choices; }

std::optional<OrientedTextureOptions> parseSurfaceTexture(const SurfaceTextureSettings& cli,
                                                          const std::string& spec, float diagonal) {
  if (!(cli.length > 0 && cli.length <= 1))
    throw ParameterError("texture_length", "", "expected a fraction of the box diagonal in (0, 1]");
  if (!(cli.density == 0 || (cli.density > 0 && cli.density < 1)))
    throw ParameterError("texture_density", "", "expected a fraction in (0, 1)");
  if (!(cli.width > 0 && cli.width <= 0.1f))
    throw ParameterError("texture_width", "", "expected a fraction of the box diagonal in (0, 0.1]");
  if (!(cli.strength >= 0 && cli.strength <= 1))
    throw ParameterError("texture_strength", "", "expected 0 to 1");
  if (cli.size < 64 || cli.size > 8192)
    throw ParameterError("texture_size", "",
                     std::to_string(cli.size) + ": expected 64 to 8192 texels");
  if (spec == "none") return std::nullopt;
  OrientedTextureOptions o;
  const size_t colon = spec.find(':');
  const std::string style = spec.substr(0, colon),
                    field = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if ((style != "lic" && style != "hatch") || (field != "pcd1" && field != "pcd2"))
    throw ParameterError("surface_texture", "",
                     "'" + spec + "': expected none, lic:pcd1, lic:pcd2, hatch:pcd1 or hatch:pcd2");
  o.style = style == "lic" ? OrientedTextureStyle::Lic : OrientedTextureStyle::Hatch;
  o.field = field == "pcd1" ? 1 : 2;
  o.strokeLength = cli.length * diagonal;
  o.strokeWidth = cli.width * diagonal;
  o.density = cli.density > 0 ? cli.density : (o.style == OrientedTextureStyle::Lic ? 0.5f : 0.3f);
  return o;
}

void checkSurfaceTexture(const SurfaceTextureSettings& cli, bool isSurface) {
  if (parseSurfaceTexture(cli, cli.spec, 1.0f) && !isSurface)
    throw ParameterError("surface_texture", "", "needs a surface input (a mesh), not a volume");
}

SurfaceTextureCache::SurfaceTextureCache(std::shared_ptr<const SurfaceDomain> surfacePtr,
                                         const SurfaceTextureSettings& cli)
    : surface_(std::move(surfacePtr)), cli_(cli) {
  const SurfaceDomain& surface = *surface_;
  Stopwatch watch;
  AtlasOptions options;
  options.size = cli.size;
  atlas_ = buildAtlas(surface.mesh(), surface.topology(), options);
  atlasMesh_ = makeAtlasMesh(surface.mesh(), atlas_);
  char line[128];
  std::snprintf(line, sizeof line, "texture atlas %d^2: %d charts, %.0f%% filled, in %.1f s",
                atlas_.size, atlas_.chartCount, 100 * atlas_.fill, watch.seconds());
  log::info(line);
}

const std::vector<uint8_t>& SurfaceTextureCache::image(const std::string& spec) {
  auto found = images_.find(spec);
  if (found != images_.end()) return found->second;
  const std::optional<OrientedTextureOptions> options =
      parseSurfaceTexture(cli_, spec, surface_->bounds().diagonal());
  KINVIS_CHECK(options.has_value(), "no texture for '" + spec + "'");
  Stopwatch watch;
  std::vector<uint8_t> image =
      makeOrientedTexture(surface_->mesh(), atlas_, surface_->curvature(), *options);
  char line[128];
  std::snprintf(line, sizeof line, "surface texture %s: %d^2 texels in %.1f s", spec.c_str(),
                atlas_.size, watch.seconds());
  log::info(line);
  return images_.emplace(spec, std::move(image)).first->second;
}

}  // namespace kinvis
