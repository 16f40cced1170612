// kinvis bake INPUT -o DIR: the texture-based precompute of Sec. V. Simulates a looped sequence
// once (Fig. 12) and stores it as surface particle textures in an atlas with density levels
// (V-A), or as a time-compressed particle volume (V-B), plus the looped tracks; `kinvis play`
// shows the result with no simulation.
#include <cmath>
#include <cstdio>
#include <fstream>

#include "bake_dir.hpp"
#include "commands.hpp"
#include "kinvis/bake/image_quality.hpp"
#include "kinvis/bake/oriented_texture.hpp"
#include "kinvis/bake/texture_bake.hpp"
#include "kinvis/bake/temporal_codec.hpp"
#include "kinvis/bake/track_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/render/batch_control.hpp"
#include "sim_options.hpp"
#include "start_view.hpp"
#include "surface_texture.hpp"

namespace kinvis::app {

namespace {

struct BakeCli {
  SimulationCli sim;
  std::string output;
  int loop = 64;
  int levels = 3;
  int atlasSize = 1024;
  int volumeSize = 128;
  int compression = 4;
  int stepsPerFrame = 1;
  int warmup = 200;
  float radius = 0.3f;          ///< surface: disc radius in mean spacings
  float voxelRadius = 1.2f;     ///< volume: ball radius in particle-grid voxels
  double fps = 30;
  SurfaceTextureCli texture;    ///< --surface-texture: a static oriented texture in the atlas (Sec. VIII)
  std::string camera;           ///< --camera: the view `play` starts with (recorded in the manifest)
};

// The seam measure as it appears in manifest.json.
nlohmann::json seamJson(const SeamMeasure& m) {
  return {{"seam_difference", m.seam}, {"consecutive_difference_median", m.consecutive}, {"ratio", m.ratio}};
}

void bakeSurface(const BakeCli& cli, const SurfaceDomain& surface, const LoopedSequence& loop,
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

void bakeVolume(const BakeCli& cli, const ScalarVolume& volume, const LoopedSequence& loop,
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

void runBake(BakeCli cli) {
  if (cli.loop < 4 || cli.loop > 4096) throw InputError("--loop", "", std::to_string(cli.loop) + ": expected 4 to 4096 frames");
  if (cli.levels < 1 || cli.levels > 8) throw InputError("--levels", "", std::to_string(cli.levels) + ": expected 1 to 8");
  if (cli.atlasSize < 64 || cli.atlasSize > 8192) throw InputError("--atlas-size", "", std::to_string(cli.atlasSize) + ": expected 64 to 8192 texels");
  if (cli.volumeSize < 8 || cli.volumeSize > 512) throw InputError("--volume-size", "", std::to_string(cli.volumeSize) + ": expected 8 to 512 voxels");
  if (cli.compression != 1 && cli.compression != 2 && cli.compression != 4 && cli.compression != 8) {
    throw InputError("--compression", "", std::to_string(cli.compression) + ": expected 1, 2, 4 or 8");
  }
  LoopOptions loopOptions;
  loopOptions.frames = cli.loop;
  loopOptions.stepsPerFrame = cli.stepsPerFrame;
  loopOptions.warmupSteps = cli.warmup;
  const float maxLifetime = maxLoopLifetime(loopOptions);
  if (cli.sim.lifetime < 0) {
    cli.sim.lifetime = maxLifetime;
  } else if (cli.sim.lifetime == 0 || cli.sim.lifetime > maxLifetime) {
    char what[160];
    std::snprintf(what, sizeof what, "%g: a loop of %d frames needs lifetimes in (0, %.1f] steps (Sec. V-A)",
                  double(cli.sim.lifetime), cli.loop, double(maxLifetime));
    throw InputError("--lifetime", "", what);
  }
  cli.sim.defaultPtf = [](const ScalarVolume& v) { return ParticleTransferFunction::everywhere(v); };
  (void)parseSurfaceTexture(cli.texture, cli.texture.spec, 1.0f);  // bad texture options fail before any work
  BakeDirWriter out(cli.output);  // a bad -o fails before any work
  installInterruptHandler();

  Stopwatch clock;
  const LoadedInput input = loadInput(cli.sim);
  checkSurfaceTexture(cli.texture, dynamic_cast<const SurfaceDomain*>(input.domain.get()) != nullptr);
  // Defaults for the view `play` starts with (its default size), which the manifest records.
  const ViewConvention view = viewConventionOf(input);
  SimulationCli sized = cli.sim;
  float particleSize = 0;
  const Camera playCamera = startCamera(input, cli.camera, float(kBakeViewWidth) / kBakeViewHeight);
  sized.down = -playCamera.up;
  const std::string chosen = applyParticleDefaults(
      sized, particleSize, *input.domain, playCamera.view(kBakeViewWidth, kBakeViewHeight));
  auto sim = makeSimulation(sized, input.domain);
  if (!chosen.empty()) log::info(chosen);
  const LoopedSequence loop = recordLoop(*sim, loopOptions);
  const double simSeconds = clock.seconds();
  checkInterrupted();
  out.write("tracks.bin", encodeTracks(loop));

  BakeManifest manifest;
  manifest.info["input"] = cli.sim.input;
  manifest.info["view"] = viewConventionName(view);
  manifest.info["camera"] = cli.camera;
  manifest.info["particle_size_px"] = particleSize;
  manifest.info["loop"] = {{"frames", loop.frames}, {"steps_per_frame", loop.stepsPerFrame},
                           {"fps", cli.fps}, {"particles_per_frame", double(loop.samples.size()) / loop.frames},
                           {"particles", loop.particleCount}, {"budget", sim->particles().size()},
                           {"lifetime_steps", cli.sim.lifetime}, {"load_and_simulate_seconds", simSeconds},
                           {"direction_consistency",
                            loopDirectionConsistency(loop, sim->options().flockRadius * sim->spacing())}};
  const Box3 box = input.domain->bounds();
  manifest.info["bounds"] = {{box.lo.x(), box.lo.y(), box.lo.z()}, {box.hi.x(), box.hi.y(), box.hi.z()}};
  if (const auto* surface = dynamic_cast<const SurfaceDomain*>(input.domain.get())) {
    manifest.kind = "surface";
    manifest.info["levels"] = cli.levels;
    bakeSurface(cli, *surface, loop, sim->spacing(), out, manifest);
  } else {
    manifest.kind = "volume";
    manifest.info["levels"] = 1;
    bakeVolume(cli, *input.volume, loop, out, manifest);
  }
  checkInterrupted();
  manifest.info["bake_seconds"] = clock.seconds();
  out.commit(manifest);
  char line[160];
  std::snprintf(line, sizeof line, "baked %s: %d frames, %zu particles, in %.1f s -> %s", manifest.kind.c_str(),
                loop.frames, loop.particleCount, clock.seconds(), cli.output.c_str());
  log::info(line);
}

}  // namespace

void addBakeCommand(CLI::App& app) {
  auto cli = std::make_shared<BakeCli>();
  CLI::App* cmd = app.add_subcommand("bake", "precompute a looped particle sequence as textures (Sec. V) for kinvis play");
  addSimulationOptions(*cmd, cli->sim);
  cmd->add_option("-o,--output", cli->output, "bake directory to write")->required();
  cmd->add_option("--loop", cli->loop, "loop length in frames (particle lifetimes are kept shorter)");
  cmd->add_option("--levels", cli->levels, "surface: density levels, each half the particles of the one before");
  cmd->add_option("--atlas-size", cli->atlasSize, "surface: texture atlas side, texels");
  cmd->add_option("--volume-size", cli->volumeSize, "volume: longest side of the particle volume, voxels");
  cmd->add_option("--compression", cli->compression, "volume: temporal compression 1, 2, 4 or 8");
  cmd->add_option("--steps-per-frame", cli->stepsPerFrame, "simulation steps between frames")->check(CLI::Range(1, 100));
  cmd->add_option("--warmup", cli->warmup, "steps simulated before the loop window")->check(CLI::Range(0, 100000));
  cmd->add_option("--radius", cli->radius, "surface: particle disc radius, in mean particle spacings")->check(CLI::Range(0.01, 5.0));
  cmd->add_option("--voxel-radius", cli->voxelRadius, "volume: particle ball radius, in particle-volume voxels")->check(CLI::Range(0.3, 8.0));
  cmd->add_option("--fps", cli->fps, "playback frames per second stored in the bake")->check(CLI::Range(1.0, 240.0));
  addSurfaceTextureOptions(*cmd, cli->texture, /*withSize=*/false);  // the texture uses the bake's atlas
  cmd->add_option("--camera", cli->camera,
                  "the view play starts with (as render --camera: front, left, anterior..., az=, el=, "
                  "dist=); the default particle count is chosen for it at 1024x768");
  cmd->callback([cli] {
    try {
      runBake(*cli);
    } catch (const Interrupted&) {
      std::fprintf(stderr, "\nkinvis: interrupted; no bake written\n");
      std::exit(130);
    }
  });
}

}  // namespace kinvis::app
