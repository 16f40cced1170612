#include "surface_texture.hpp"

#include <cstdio>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"

namespace kinvis::app {

const std::vector<std::string>& surfaceTextureChoices() {
  static const std::vector<std::string> choices = {"none", "lic:pcd1", "lic:pcd2", "hatch:pcd1",
                                                   "hatch:pcd2"};
  return choices;
}

void addSurfaceTextureOptions(CLI::App& cmd, SurfaceTextureCli& cli, bool withSize) {
  const std::string group = "Oriented surface texture (Sec. VIII)";
  cmd.add_option(
         "--surface-texture", cli.spec,
         "static texture along a principal direction, fixed to the surface: none, lic:pcd1, "
         "lic:pcd2 (line integral convolution), hatch:pcd1, hatch:pcd2 (strokes)")
      ->group(group);
  cmd.add_option("--texture-length", cli.length,
                 "texture stroke length, fraction of the box diagonal (default 0.03)")
      ->group(group);
  cmd.add_option(
         "--texture-density", cli.density,
         "lic: fraction of white noise; hatch: fraction of the surface under strokes; in (0,1) "
         "(default 0.5 lic, 0.3 hatch)")
      ->group(group);
  cmd.add_option("--texture-width", cli.width,
                 "hatch stroke width, fraction of the box diagonal (default 0.003)")
      ->group(group);
  cmd.add_option("--texture-strength", cli.strength,
                 "how strongly the texture modulates the surface colour, 0..1 (default 1)")
      ->group(group);
  if (withSize)
    cmd.add_option("--texture-size", cli.size,
                   "texture atlas texels per side, 64..8192 (default 2048)")
        ->group(group);
}

std::optional<OrientedTextureOptions> parseSurfaceTexture(const SurfaceTextureCli& cli,
                                                          const std::string& spec, float diagonal) {
  if (!(cli.length > 0 && cli.length <= 1))
    throw InputError("--texture-length", "", "expected a fraction of the box diagonal in (0, 1]");
  if (!(cli.density == 0 || (cli.density > 0 && cli.density < 1)))
    throw InputError("--texture-density", "", "expected a fraction in (0, 1)");
  if (!(cli.width > 0 && cli.width <= 0.1f))
    throw InputError("--texture-width", "", "expected a fraction of the box diagonal in (0, 0.1]");
  if (!(cli.strength >= 0 && cli.strength <= 1))
    throw InputError("--texture-strength", "", "expected 0 to 1");
  if (cli.size < 64 || cli.size > 8192)
    throw InputError("--texture-size", "",
                     std::to_string(cli.size) + ": expected 64 to 8192 texels");
  if (spec == "none") return std::nullopt;
  OrientedTextureOptions o;
  const size_t colon = spec.find(':');
  const std::string style = spec.substr(0, colon),
                    field = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if ((style != "lic" && style != "hatch") || (field != "pcd1" && field != "pcd2"))
    throw InputError("--surface-texture", "",
                     "'" + spec + "': expected none, lic:pcd1, lic:pcd2, hatch:pcd1 or hatch:pcd2");
  o.style = style == "lic" ? OrientedTextureStyle::Lic : OrientedTextureStyle::Hatch;
  o.field = field == "pcd1" ? 1 : 2;
  o.strokeLength = cli.length * diagonal;
  o.strokeWidth = cli.width * diagonal;
  o.density = cli.density > 0 ? cli.density : (o.style == OrientedTextureStyle::Lic ? 0.5f : 0.3f);
  return o;
}

void checkSurfaceTexture(const SurfaceTextureCli& cli, bool isSurface) {
  if (parseSurfaceTexture(cli, cli.spec, 1.0f) && !isSurface)
    throw InputError("--surface-texture", "", "needs a surface input (a mesh), not a volume");
}

SurfaceTextureCache::SurfaceTextureCache(const SurfaceDomain& surface, const SurfaceTextureCli& cli)
    : surface_(surface), cli_(cli) {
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
      parseSurfaceTexture(cli_, spec, surface_.bounds().diagonal());
  KINVIS_CHECK(options.has_value(), "no texture for '" + spec + "'");
  Stopwatch watch;
  std::vector<uint8_t> image =
      makeOrientedTexture(surface_.mesh(), atlas_, surface_.curvature(), *options);
  char line[128];
  std::snprintf(line, sizeof line, "surface texture %s: %d^2 texels in %.1f s", spec.c_str(),
                atlas_.size, watch.seconds());
  log::info(line);
  return images_.emplace(spec, std::move(image)).first->second;
}

}  // namespace kinvis::app
