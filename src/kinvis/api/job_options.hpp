#pragma once
// One job's options as typed settings, and the one setter that fills them from an option's text
// (docs/api.md "Options"). The name is an option of the schema (option_schema.hpp); the text is
// checked against its spec (range, choices) and parsed into the field the schema's row names.
// The command line, presets (TOML), the viewer's "load preset" and the gallery all set options
// through here.
#include <string>
#include <utility>
#include <vector>

#include "kinvis/api/bake_job.hpp"
#include "kinvis/api/input.hpp"
#include "kinvis/api/option_schema.hpp"
#include "kinvis/api/render_sequence.hpp"
#include "kinvis/api/simulation_setup.hpp"
#include "kinvis/io/load_volume.hpp"

namespace kinvis {

/// The options of a play that render has no row for (Playback group); play takes render's rows for
/// the rest (playOptions, play_job.hpp).
struct PlayJobOptions {
  int startFrame = 0;     ///< loop frame of the first output frame
  double fps = 0;         ///< 0 = the bake's rate
  float density = 1;      ///< fraction of the baked particles shown
  bool tracks = false;    ///< draw the looped tracks as particles
  std::string reference;  ///< a bake to compare every frame with ("" = none)
  std::string metrics;    ///< playback timings as JSON ("" = none)
};

/// Every job option, typed. The defaults are the schema's.
struct JobOptions {
  std::string input;  ///< a mesh or volume file, or builtin:NAME?k=v
  /// dims, type, spacing, header_bytes, endian as given: they are checked together
  /// (inputOptions), since type and spacing mean nothing without dims.
  RawVolumeText raw;
  LevelSetOptions levels;  ///< iso, ptf, scale, max_memory
  SimulationSetup
      simulation;         ///< particles (0 = from the view), seed, speed, rules, radii, lifetime
  int threads = 0;        ///< worker threads (0 = all cores)
  RenderSettings render;  ///< size, warmup, camera, look, tf (loaded), texture, ...
  std::string tf;         ///< the tf option as given (render.tf holds it loaded)
  int frames = 0;         ///< 0 = by the output: 1 for a .png, else 150
  double fps = 30;
  std::string metrics;  ///< metrics JSON of the final state ("" = none)
  /// loop, levels, atlas_size, ... (Bake group); bakeSettings() adds the rows bake shares.
  BakeSettings bake;
  PlayJobOptions play;  ///< start_frame, play's fps and density, tracks, ... (Playback group)
  std::vector<std::string> given;  ///< the names of the options set, each once, first given first
};

/// Whether the option `name` was set (from any front end, a preset included).
bool optionGiven(const JobOptions& options, const std::string& name);
/// How to bake: the Bake rows, and the rows bake shares with render and the simulation (camera,
/// fps, the oriented texture, lifetime when given).
BakeSettings bakeSettings(const JobOptions& options);

/// Sets the schema option `name` from `text`, as the command line spells its value: numbers
/// checked against the range, choices against the list, flags true|false, the rest parsed by
/// the option (a size WxH, a colour, a TF file or preset, RULE.PARAM=VALUE). A repeatable option
/// (`set`) adds a value. ParameterError(name, ...) for an unknown name or a bad value.
void setOption(JobOptions& options, const std::string& name, const std::string& text);
/// Sets the option to exactly `texts`: a repeatable option forgets its earlier values first;
/// any other takes one text. ParameterError(name, ...) as setOption.
void setOptionValues(JobOptions& options, const std::string& name,
                     const std::vector<std::string>& texts);
/// One option and its value as text, in the order given.
using OptionText = std::pair<std::string, std::string>;
/// setOption for each, in order.
void setOptions(JobOptions& options, const std::vector<OptionText>& values);

/// Why `text` is not a valid value of `spec` ("" when it is): numbers out of range or not a
/// number, a choice not in the list, a flag not true|false. The command line's checks say this.
std::string optionValueProblem(const OptionSpec& spec, const std::string& text);

/// The input the options name: raw options and isovalues parsed and checked together
/// (ParameterError("dims" | "type" | "spacing" | ..., ...); type or spacing given for a mesh).
InputOptions inputOptions(const JobOptions& options);

/// The command-line words of `values`: `--spelling VALUE` each (flags `--spelling` when true,
/// nothing when false), values quoted for a POSIX shell where they need it.
std::string commandLineWords(const std::vector<OptionText>& values);
/// `text` quoted for a POSIX shell when it holds anything but letters, digits and ,.:=_+-/#%@
std::string shellWord(const std::string& text);

// The parsers of the text options, one line of ParameterError each.
/// "WxH", 8..8192 pixels each; ParameterError("size", ...).
void parseSize(const std::string& text, int& width, int& height);
/// `iso`: V[,V2...] (empty text: none); ParameterError("iso", ...).
std::vector<double> parseIsovalues(const std::string& text);
/// `prefer`: X,Y,Z:K (world) or down[:K]; ParameterError("prefer", ...).
PreferSetup parsePrefer(const std::string& text);
/// `set`: RULE.PARAM=VALUE; ParameterError("set" | "RULE.PARAM", ...).
RuleParameterValue parseRuleAssignment(const std::string& assignment);

}  // namespace kinvis
