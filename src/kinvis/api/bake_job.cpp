#include "kinvis/api/bake_job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "kinvis/api/option_schema.hpp"
#include "kinvis/api/render_sequence.hpp"
#include "kinvis/api/start_view.hpp"
#include "kinvis/bake/image_quality.hpp"
#include "kinvis/bake/loop.hpp"
#include "kinvis/bake/oriented_texture.hpp"
#include "kinvis/bake/surface_splat.hpp"
#include "kinvis/bake/temporal_codec.hpp"
#include "kinvis/bake/texture_bake.hpp"
#include "kinvis/bake/track_file.hpp"
#include "kinvis/bake/volume_splat.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/particles/volume_domain.hpp"

namespace kinvis {
namespace {

// The seam measure as it appears in manifest.json.
nlohmann::json seamJson(const SeamMeasure& m) {
  return {{"seam_difference", m.seam}, {"consecutive_difference_median", m.consecutive}, {"ratio", m.ratio}};
}

void bakeSurface(const BakeSettings& cli, const SurfaceDomain& surface, const LoopedSequence& loop,
                 float spacing, BakeDirWriter& out, BakeManifest& manifest) {
  Stopwatch watch;
  AtlasOptions atlasOptions;
  atlasOptions.size = cli.atlasSize;
  const SurfaceAtlas atlas = buildAtlas(surface.mesh(), surface.topology(), atlasOptions);
  const SurfaceSplatter splatter(surface.mesh(), surface.topology(), atlas);
  const double atlasSeconds = watch.seconds();
  const float radius = cli.radius * spacing;
  TextureLayers layers = bakeSurfaceTextures(loop, splatter, cli.atlasSize, cli.levels, radius);
  const double splatSeconds = watch.seconds() - atlasSeconds;
  const size_t texels = size_t(cli.atlasSize) * size_t(cli.atlasSize);
  const SeamMeasure seam = measureSeam(layers.data(0), texels, loop.frames);

  out.write("atlas-mesh.bin", encodeAtlasMesh(makeAtlasMesh(surface.mesh(), atlas)));
  if (const auto texture = parseSurfaceTexture(cli.texture, cli.texture.spec, surface.bounds().diagonal())) {
    SurfaceTextureImage image{cli.atlasSize, makeOrientedTexture(surface.mesh(), atlas, surface.curvature(), *texture)};
    out.write("surface-texture.bin", encodeSurfaceTexture(image));
    manifest.info["surface_texture"] = {{"spec", cli.texture.spec}, {"strength", cli.texture.strength}};
  }
  writeTextureLayers(layers, out.pathOf("surface-frames.bin"));
  out.added("surface-frames.bin");
  nlohmann::json levels = nlohmann::json::array();
  for (int l = 0; l < cli.levels; ++l) {
    double mean = 0;
    for (int f = 0; f < loop.frames; ++f) {
      const uint8_t* t = layers.data(layers.layer(l, f));
      uint64_t sum = 0;
      for (size_t i = 0; i < texels; ++i) sum += t[i];
      mean += double(sum) / (255.0 * double(texels) * loop.frames);
    }
    levels.push_back({{"density", levelDensity(l)}, {"mean_coverage", mean}});
  }
  manifest.info["surface"] = {
      {"atlas_size", cli.atlasSize}, {"charts", atlas.chartCount}, {"atlas_fill", atlas.fill},
      {"atlas_from_file_uvs", atlas.fromFile}, {"texels_per_world", atlas.texelsPerWorld},
      {"particle_radius_world", radius}, {"levels", levels},
      {"bytes_per_frame", double(texels) * cli.levels},
      {"atlas_seconds", atlasSeconds}, {"splat_seconds", splatSeconds}};
  manifest.info["seam"] = seamJson(seam);
  char line[200];
  std::snprintf(line, sizeof line, "atlas %d^2 (%d charts, %.0f%% filled), %d levels x %d frames splatted in %.1f s; seam %.3f vs %.3f between frames",
                cli.atlasSize, atlas.chartCount, 100 * atlas.fill, cli.levels, loop.frames, splatSeconds, seam.seam, seam.consecutive);
  log::info(line);
}

void bakeVolume(const BakeSettings& cli, const ScalarVolume& volume, const LoopedSequence& loop,
                BakeDirWriter& out, BakeManifest& manifest) {
  Stopwatch watch;
  const ParticleVolumeGrid grid = particleGridFor(volume, cli.volumeSize);
  const std::vector<uint8_t> frames = bakeVolumeFrames(loop, grid, cli.voxelRadius);
  const double splatSeconds = watch.seconds();
  const size_t voxels = size_t(grid.dims.prod());
  const SeamMeasure seam = measureSeam(frames.data(), voxels, loop.frames);
  TemporalCodecOptions codec;
  codec.ratio = cli.compression;
  const EncodedVolumeSequence encoded = encodeVolumeSequence(frames.data(), grid.dims, loop.frames, codec);
  const double encodeSeconds = watch.seconds() - splatSeconds;
  double psnrSum = 0, psnrWorst = INFINITY;  // voxel-space quality of the compression
  std::vector<uint8_t> decoded(voxels);
  for (int f = 0; f < loop.frames; ++f) {
    decodeFrame(encoded, f, decoded.data());
    const double p = psnr(frames.data() + size_t(f) * voxels, decoded.data(), voxels);
    psnrSum += std::isfinite(p) ? p : 99.0;
    psnrWorst = std::min(psnrWorst, p);
  }
  out.write("volume.bin", encodeScalarVolume(volume));
  {
    std::ofstream file(out.pathOf("particles-volume.bin"), std::ios::binary);
    writeEncodedSequence(encoded, file);
    file.close();
    if (!file) throw InputError(out.pathOf("particles-volume.bin"), "", "write failed (disk full?)");
  }
  out.added("particles-volume.bin");
  manifest.info["volume"] = {
      {"grid", {grid.dims.x(), grid.dims.y(), grid.dims.z()}},
      {"grid_origin", {grid.origin.x(), grid.origin.y(), grid.origin.z()}},
      {"voxel_size", grid.voxelSize}, {"particle_radius_voxels", cli.voxelRadius},
      {"compression", cli.compression}, {"bytes_per_frame", encoded.bytesPerFrame()},
      {"raw_bytes_per_frame", double(voxels)},
      {"psnr_mean_db", psnrSum / loop.frames}, {"psnr_worst_db", std::isfinite(psnrWorst) ? psnrWorst : 99.0},
      {"splat_seconds", splatSeconds}, {"encode_seconds", encodeSeconds}};
  manifest.info["seam"] = seamJson(seam);
  char line[220];
  std::snprintf(line, sizeof line, "particle volume %dx%dx%d x %d frames, %dx compressed to %.0f kB/frame (PSNR %.1f dB) in %.1f s; seam %.2f vs %.2f between frames",
                grid.dims.x(), grid.dims.y(), grid.dims.z(), loop.frames, cli.compression,
                encoded.bytesPerFrame() / 1024.0, psnrSum / loop.frames, splatSeconds + encodeSeconds, seam.seam, seam.consecutive);
  log::info(line);
}

}  // namespace

void checkBakeSettings(const BakeSettings& s) {
  // The ranges are the schema's rows (option_schema.cpp), as the front ends check them.
  for (const auto& [name, value] : std::initializer_list<std::pair<const char*, double>>{
           {"loop", s.loop},
           {"levels", s.levels},
           {"atlas_size", s.atlasSize},
           {"volume_size", s.volumeSize},
           {"compression", s.compression},
           {"bake_steps_per_frame", s.stepsPerFrame},
           {"bake_warmup", s.warmup},
           {"fps", s.fps}})
    checkOptionValue(optionSpec(name), value);
  // Single-precision fields: a bound given as text (radius 0.01) is in range once rounded too.
  for (const auto& [name, value] :
       {std::pair<const char*, float>{"radius", s.radius}, {"voxel_radius", s.voxelRadius}}) {
    const OptionSpec& spec = optionSpec(name);
    if (!(value >= float(spec.min) && value <= float(spec.max))) checkOptionValue(spec, value);
  }
  if (s.compression & (s.compression - 1))
    throw ParameterError("compression", "",
                         std::to_string(s.compression) + ": expected 1, 2, 4 or 8");
  LoopOptions loop;
  loop.frames = s.loop, loop.stepsPerFrame = s.stepsPerFrame, loop.warmupSteps = s.warmup;
  const float longest = maxLoopLifetime(loop);
  if (s.lifetime && !(*s.lifetime > 0 && *s.lifetime <= longest)) {
    char what[160];
    std::snprintf(what, sizeof what, "%g: a loop of %d frames needs lifetimes in (0, %.1f] steps (Sec. V-A)",
                  double(*s.lifetime), s.loop, double(longest));
    throw ParameterError("lifetime", "", what);
  }
  (void)parseSurfaceTexture(s.texture, s.texture.spec, 1.0f);
}


BakeSummary bakeToDirectory(const BakeSettings& settings, const LoadedInput& input, SimulationSetup setup,
                            BakeDirWriter& out, const RunControl& control) {
  checkBakeSettings(settings);
  checkSurfaceTexture(settings.texture, dynamic_cast<const SurfaceDomain*>(input.domain.get()) != nullptr);
  LoopOptions loopOptions;
  loopOptions.frames = settings.loop;
  loopOptions.stepsPerFrame = settings.stepsPerFrame;
  loopOptions.warmupSteps = settings.warmup;
  // Lifetimes must fit inside the loop, so every particle is born and dies within it (Sec. V-A).
  setup.options.lifetime = settings.lifetime ? *settings.lifetime : maxLoopLifetime(loopOptions);

  Stopwatch clock;
  // Defaults for the view `play` starts with (its default size), which the manifest records.
  const ViewConvention view = viewConventionOf(input);
  float particleSize = 0;
  const Camera playCamera = startCamera(input, settings.camera, float(kBakeViewWidth) / kBakeViewHeight);
  setup.down = -playCamera.up;
  const bool countChosen = setup.options.particles == 0;
  std::string chosen = applyParticleDefaults(setup.options.particles, particleSize, *input.domain,
                                             playCamera.view(kBakeViewWidth, kBakeViewHeight));
  if (countChosen && input.volume) {
    // Splatted particles need room of their own: at the view's count they can overlap into a coat
    // over the level set, and a played texture then shows a surface, not moving particles. At most
    // one particle per (kSplatSpacing splat radii)^2 of level set.
    constexpr double kSplatSpacing = 3.5;
    const double voxel = particleGridFor(*input.volume, settings.volumeSize).voxelSize;
    const double spacing = kSplatSpacing * settings.voxelRadius * voxel;
    const size_t roomy = std::max<size_t>(1, size_t(input.domain->area() / (spacing * spacing)));
    if (roomy < setup.options.particles) {
      setup.options.particles = roomy;
      char line[200];
      std::snprintf(line, sizeof line, "%zu particles: a mean spacing of %.1f splat radii in the particle volume; ",
                    roomy, kSplatSpacing);
      chosen = line + log::spelled("particles") + " to change";
    }
  }
  auto sim = makeSimulation(setup, input.domain);
  if (!chosen.empty()) log::info(chosen);
  control.check();
  const LoopedSequence loop = recordLoop(*sim, loopOptions);
  const double simSeconds = clock.seconds();
  control.check();
  out.write("tracks.bin", encodeTracks(loop));

  BakeManifest manifest;
  manifest.info["input"] = input.name;
  manifest.info["view"] = viewConventionName(view);
  manifest.info["camera"] = settings.camera;
  manifest.info["particle_size_px"] = particleSize;
  manifest.info["loop"] = {{"frames", loop.frames}, {"steps_per_frame", loop.stepsPerFrame},
                           {"fps", settings.fps}, {"particles_per_frame", double(loop.samples.size()) / loop.frames},
                           {"particles", loop.particleCount}, {"budget", sim->particles().size()},
                           {"lifetime_steps", setup.options.lifetime}, {"load_and_simulate_seconds", simSeconds},
                           {"direction_consistency",
                            loopDirectionConsistency(loop, sim->options().flockRadius * sim->spacing())}};
  const Box3 box = input.domain->bounds();
  manifest.info["bounds"] = {{box.lo.x(), box.lo.y(), box.lo.z()}, {box.hi.x(), box.hi.y(), box.hi.z()}};
  if (const auto* surface = dynamic_cast<const SurfaceDomain*>(input.domain.get())) {
    manifest.kind = "surface";
    manifest.info["levels"] = settings.levels;
    bakeSurface(settings, *surface, loop, sim->spacing(), out, manifest);
  } else {
    manifest.kind = "volume";
    manifest.info["levels"] = 1;
    bakeVolume(settings, *input.volume, loop, out, manifest);
    manifest.info["volume"]["field_scale"] = input.fieldScale;  // play shades the same field
    // The level sets the particles were simulated on: play shows them as `render` does.
    const ParticleTransferFunction& ptf = static_cast<const VolumeDomain&>(*input.domain).ptf();
    manifest.info["volume"]["ptf"] = {{"scalars", ptf.scalars()}, {"weights", ptf.weights()}};
    // And the volume rendering `render` gives this input, so that play at its defaults looks the same.
    manifest.info["volume"]["rendering_tf"] = defaultRenderingTf(input, false).toText();
  }
  control.check();
  manifest.info["bake_seconds"] = clock.seconds();
  out.commit(manifest);
  char line[160];
  std::snprintf(line, sizeof line, "baked %s: %d frames, %zu particles, in %.1f s", manifest.kind.c_str(),
                loop.frames, loop.particleCount, clock.seconds());
  log::info(line);
  return {manifest.kind, loop.frames, loop.particleCount, clock.seconds()};
}

}  // namespace kinvis
