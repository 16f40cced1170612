#pragma once
// The one table of kinvis's job options (docs/api.md "Options"): each option's API name, kind,
// valid range or choices, default, one line of documentation and whether the viewer can change
// it live. The command line adds its options from it (spelling, help, range checks), Python
// takes its keyword arguments from it (spelling, checks, docstrings), the viewer's panel takes
// its slider ranges and its list of live options from it, and each row says which field of
// JobOptions it sets: the one setter (job_options.hpp) that the command line, presets, the
// viewer's "load preset" and the gallery share. `bake` and `play` take the rows of their own
// groups and the rows of render's they share (bakeOptionRows, playOptionRows). Rule parameters
// have their own table, Rule::params().
#include <limits>
#include <string>
#include <vector>

namespace kinvis {

struct JobOptions;

/// Sets an option's field from its checked value: `text` as given, `number` its value for
/// Number and Integer options (1 or 0 for a Flag).
using OptionApply = void (*)(JobOptions& options, const std::string& text, double number);

/// What values an option takes.
enum class OptionKind {
  Number,   ///< a real number in [min, max]
  Integer,  ///< an integer in [min, max]
  Flag,     ///< on when given (command line), a bool elsewhere
  Choice,   ///< one of `choices`
  Text,     ///< free text parsed by its consumer (a path, a spec, a list)
};

/// One option.
struct OptionSpec {
  std::string name;   ///< API name, snake_case: particle_size
  /// The parameter the front ends spell and errors name, when it is not `name`: an option of one
  /// command spelled as another command's option of another meaning or default (play's density,
  /// a fraction shown; bake's warmup). parameterName() gives it.
  std::string spelling;
  std::string group;  ///< help section: "Simulation", "Volume input", "Rendering", ...
  OptionKind kind = OptionKind::Text;
  double min = -std::numeric_limits<double>::infinity();  ///< Number / Integer: valid range
  double max = std::numeric_limits<double>::infinity();
  bool minExclusive = false;  ///< the range is (min, max]
  /// Number: the range a slider offers (may be narrower than [min, max]); 0, 0 = [min, max].
  double sliderMin = 0, sliderMax = 0;
  std::vector<std::string> choices;  ///< Choice: the values
  std::string defaultText;           ///< the default as text ("" = none / chosen from the data)
  std::string doc;                   ///< one line, with units
  /// The viewer applies it while running and writes it from its live state when it saves a
  /// preset (other options given to `view` are copied into the preset as given).
  bool live = false;
  bool repeatable = false;        ///< given any number of times, each value kept (`set`)
  /// Python (docs/python.md): the keyword argument that sets it ("" = `name`). A text of integer
  /// parts joined by 'x' (size's WxH, each part in [min, max]) is one keyword per part, listed
  /// with commas: "width,height".
  std::string keyword;
  /// Python: where the option is set when no keyword argument sets it ("" = one does), e.g.
  /// "kinvis.set_threads()".
  std::string pythonElsewhere;
  OptionApply apply = nullptr;    ///< the field of JobOptions it sets
  void (*clear)(JobOptions&) = nullptr;  ///< repeatable: forgets the values given so far
};

/// Every job option, grouped, in the order help lists them.
const std::vector<OptionSpec>& optionSchema();
/// The option with this API name; KINVIS_CHECK failure for an unknown name (a programming error).
const OptionSpec& optionSpec(const std::string& name);
/// The option with this API name, or nullptr.
const OptionSpec* findOptionSpec(const std::string& name);
/// Throws ParameterError(spec.name, ...) unless `value` is valid for a Number or Integer option.
void checkOptionValue(const OptionSpec& spec, double value);
/// Throws ParameterError(spec.name, ...) unless `value` is one of a Choice option's choices.
void checkOptionChoice(const OptionSpec& spec, const std::string& value);
/// The Python keyword arguments of an option, one per part (size: width, height); none when
/// `pythonElsewhere` names where Python sets it.
std::vector<std::string> pythonKeywords(const OptionSpec& spec);
/// The parameter an option is spelled as and its errors name: `spelling`, else `name`.
const std::string& parameterName(const OptionSpec& spec);
/// The rows of `groups` (but `skip`), in the schema's order, then the rows named in `more`.
std::vector<const OptionSpec*> optionRows(const std::vector<std::string>& groups,
                                          const std::vector<std::string>& skip = {},
                                          const std::vector<std::string>& more = {});
/// The rows bake takes besides the simulation's (the groups Simulation, Volume input, Raw volume
/// input): the Bake group, the oriented texture's but texture_size (the texture is in the bake's
/// atlas), and render's camera and fps.
const std::vector<const OptionSpec*>& bakeOptionRows();
/// The rows play takes: the Playback group and render's rows of the same meaning (frames, size,
/// camera, orbit, the particle look, the scene, tf, volume_step, volume_opacity, iso, ptf).
const std::vector<const OptionSpec*>& playOptionRows();
/// The slider range of a Number option: [sliderMin, sliderMax], or [min, max] when not set.
std::pair<double, double> sliderRange(const OptionSpec& spec);

}  // namespace kinvis
