#pragma once
// Options of `kinvis play` shared by its file output (cmd_play.cpp) and its window
// (play_window.cpp), and how they become PlaySettings.
#include <CLI/CLI.hpp>
#include <string>

#include "kinvis/api/play_job.hpp"

namespace kinvis::app {

/// Values of the play options as parsed.
struct PlayCli {
  std::string dir;                 ///< the bake directory
  std::string output;              ///< "" = open a window
  int frames = 0;                  ///< 0 = two loops (one frame for a .png)
  int startFrame = 0;              ///< loop frame of the first output frame
  double fps = 0;                  ///< 0 = the bake's rate
  std::string size = "1024x768";   ///< WxH pixels
  std::string camera;              ///< --camera spec (names follow the bake's view convention)
  float orbit = 0;                 ///< degrees the camera turns over the sequence
  float density = 1;               ///< fraction of the baked particles shown
  bool tracks = false;             ///< draw the looped tracks as particles
  std::string particleColor;       ///< "" = orange
  std::string shape = "point";     ///< tracks: particle shape
  std::string color = "constant";  ///< tracks: colour modes
  float particleSize = 0;  ///< tracks: pixels; 0 = the bake's choice (BakeData::particleSize)
  std::string background, surfaceColor;
  bool gooch = false;
  std::string tf;                  ///< volume rendering TF
  std::string iso, ptf;            ///< volume: particle TF at playback
  float volumeStep = 1, volumeOpacity = 1;
  std::string metrics;             ///< playback timings as JSON
  std::string reference;           ///< a bake to compare every frame with (PSNR, SSIM in --metrics)
  std::string screenshot;          ///< window: PNG of the last frame
};

/// Adds the options (and the positional DIR) to the command.
void addPlayOptions(CLI::App& command, PlayCli& cli);
/// Checks and turns the appearance options into settings (InputError for bad values).
void preparePlay(const PlayCli& cli, PlaySettings& play, SceneSettings& settings);
/// Sets play.ptf from --iso / --ptf for a volume bake (rejects them for a surface bake).
void applyPlayPtf(const PlayCli& cli, const BakeData& data, PlaySettings& play);
/// Opens the playback window (rotate, zoom, density slider, particle TF) until it is closed.
void runPlayWindow(const PlayCli& cli);

}  // namespace kinvis::app
