#include "play_options.hpp"

#include "kinvis/core/error.hpp"
#include "kinvis/look/particle_style.hpp"
#include "sim_options.hpp"

namespace kinvis::app {

void addPlayOptions(CLI::App& cmd, PlayCli& cli) {
  cmd.add_option("DIR", cli.dir, "bake directory written by kinvis bake")->required();
  cmd.add_option("-o,--output", cli.output, "FILE.mp4, FILE.gif, FILE.png or frames/%04d.png (default: a window)");
  cmd.add_option("--frames", cli.frames, "frames to write (default two loops)")->check(CLI::Range(1, 1000000));
  cmd.add_option("--start-frame", cli.startFrame, "loop frame of the first output frame")->check(CLI::NonNegativeNumber);
  cmd.add_option("--fps", cli.fps, "frames per second (default: the bake's)")->check(CLI::Range(1.0, 240.0));
  cmd.add_option("--size", cli.size, "WxH pixels");
  cmd.add_option("--camera", cli.camera,
                 "camera: a view (front|back|left|right|top|bottom, anatomical names for oriented "
                 "volumes) and/or az=DEG,el=DEG,dist=SCALE or eye=X,Y,Z,target=X,Y,Z[,up=X,Y,Z]");
  cmd.add_option("--orbit", cli.orbit, "degrees the camera turns about the up axis over the sequence");
  cmd.add_option("--density", cli.density, "fraction of the baked particles shown (blends density levels)")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_flag("--tracks", cli.tracks, "draw the looped tracks as particles instead of the textures");
  cmd.add_option("--particle-color", cli.particleColor, "particle colour R,G,B in [0,1] or #rrggbb");
  cmd.add_option("--shape", cli.shape, "tracks: point|perspective|density|disc|stroke");
  cmd.add_option("--color", cli.color, "tracks: colour modes, '+'-combined (constant, gooch, temperature, curvature)");
  cmd.add_option("--particle-size", cli.particleSize,
                 "tracks: particle size, pixels (default: the bake's)")
      ->check(CLI::Range(0.5, 64.0));
  cmd.add_option("--background", cli.background, "background colour");
  cmd.add_option("--surface-color", cli.surfaceColor, "surface colour");
  cmd.add_flag("--gooch", cli.gooch, "Gooch warm/cool shading of the surface");
  cmd.add_option("--tf", cli.tf, "volume: rendering transfer function, file or preset");
  cmd.add_option("--iso", cli.iso, "volume: show particles only near these values V[,V2...] (particle TF)");
  cmd.add_option("--ptf", cli.ptf, "volume: particle transfer function file: which values show particles");
  cmd.add_option("--volume-step", cli.volumeStep, "volume: ray step, voxels")->check(CLI::Range(0.1, 8.0));
  cmd.add_option("--volume-opacity", cli.volumeOpacity, "volume: multiplies the TF opacity")->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--metrics", cli.metrics, "write playback timings (frames/s, GPU bytes) as JSON");
  cmd.add_option("--reference", cli.reference,
                 "with -o: render this bake too (e.g. the uncompressed one) and put PSNR and SSIM of every frame against it in --metrics");
  cmd.add_option("--screenshot", cli.screenshot, "window: save the last frame as PNG");
}

void preparePlay(const PlayCli& cli, PlaySettings& play, SceneSettings& settings) {
  play.density = cli.density;
  play.tracks = cli.tracks;
  if (!cli.particleColor.empty()) play.particleColor = parseColor(cli.particleColor, "particle_color");
  play.style.shape = parseParticleShape(cli.shape, "shape");
  play.style.colorModes = parseColorModes(cli.color, "color");
  play.style.sizePixels = cli.particleSize > 0 ? cli.particleSize : 4.0f;  // loadBake's default
  settings.shape = play.style.shape;
  if (!cli.background.empty()) settings.background = parseColor(cli.background, "background");
  if (!cli.surfaceColor.empty()) settings.surface.color = parseColor(cli.surfaceColor, "surface_color");
  settings.surface.gooch = cli.gooch;
  settings.volume.stepVoxels = cli.volumeStep;
  settings.volume.opacityScale = cli.volumeOpacity;
  settings.volume.particleColor = play.particleColor;
}

void applyPlayPtf(const PlayCli& cli, const BakeData& data, PlaySettings& play) {
  if (cli.iso.empty() && cli.ptf.empty()) return;
  const char* option = cli.iso.empty() ? "--ptf" : "--iso";
  if (!data.isVolume()) throw InputError(option, "", "applies to volume bakes; " + data.dir + " is a surface bake");
  const std::vector<double> isos = parseIsovalues(cli.iso);
  if (!isos.empty()) {  // particles of a whole-volume bake lie on every level: a visible band
    const auto [lo, hi] = data.volume->valueRange();
    play.ptf = ParticleTransferFunction::narrow(isos, 0.02 * (double(hi) - double(lo)));
  } else {
    play.ptf = makeParticleTf(*data.volume, {}, cli.ptf);
  }
}

}  // namespace kinvis::app
