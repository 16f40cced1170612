#pragma once
// Presets (DESIGN.md "--preset FILE.toml"): every command-line option can come from a TOML file,
// and an option given on the command line wins over the preset. Keys are the long option names
// (`particles = 20000`, `particle-size = 3`), grouped in tables only for reading; two tables are
// special: [rules] (`enabled = [...]` and one [rules.NAME] table of parameters per rule) and
// [camera] (view, eye, target, up, fov, az, el, dist: the parts of --camera; and orbit). A key that
// no kinvis command knows is an error with its line; a key of another command (e.g. `size` given to
// `simulate`) is skipped, so one preset serves `view`, `render` and `simulate`. See docs/viewer.md.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "kinvis/api/job_options.hpp"

namespace kinvis::app {

/// Adds `--preset FILE` to `command`. When given, the file fills every option of the command
/// that the command line left unset (options marked configurable(false) are never filled).
/// Must be called after the parent app exists; the other options may be added before or after.
void addPresetOption(CLI::App& command, std::string& path);

/// Reads the preset at `path` and fills the unset options of `command` (what --preset does).
/// Throws InputError(path, "line N", ...) for syntax errors, unknown keys and bad values.
void applyPreset(CLI::App& command, const std::string& path);

/// The job options a preset gives on top of `options`, each value set through kinvis::setOption
/// (what the viewer's "load preset" does: no command line, no command tree parsed). `command`
/// only names the keys to skip: options of kinvis commands that are not job options (e.g.
/// `steps` of `simulate`). InputError(path, "line N", ...) as applyPreset.
JobOptions presetOptions(const std::string& path, const CLI::App& command, JobOptions options = {});

/// Builds the text of a preset, one `key = value` line at a time (what the viewer saves).
class PresetWriter {
 public:
  /// Starts with a header comment naming the commands that read it.
  PresetWriter();
  /// A `# text` line.
  void comment(const std::string& text);
  /// Starts a `[name]` table (dotted names like rules.pcd are sub-tables).
  void table(const std::string& name);
  /// `key = "text"` with TOML escapes.
  void value(const std::string& key, const std::string& text);
  /// `key = "text"` for C strings (so a literal does not pick the bool overload).
  void value(const std::string& key, const char* text) { value(key, std::string(text)); }
  /// `key = 123`.
  void value(const std::string& key, long long number);
  /// `key = 1.25` with the shortest text that reads back as the same float.
  void value(const std::string& key, float number);
  /// `key = true|false`.
  void value(const std::string& key, bool flag);
  /// `key = [x, y, z]`, shortest float texts.
  void value(const std::string& key, const std::vector<float>& numbers);
  /// `key = ["a", "b"]`.
  void value(const std::string& key, const std::vector<std::string>& texts);
  /// The whole file.
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

/// Shortest decimal text that reads back as exactly `x`.
std::string shortestFloat(float x);

}  // namespace kinvis::app
