#pragma once
// Pieces shared by the `kinvis study` commands (generate, analyze, serve): the manifest as JSON,
// the embedded study page, and the subcommand registrations.
#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "kinvis/api/job_options.hpp"
#include "kinvis/study/answers.hpp"

namespace kinvis::app {

/// One file of the study page (web/study), compiled into the program.
struct StudyWebFile {
  const char* name;  ///< file name, e.g. "index.html"
  std::string_view contents;
};
/// The page files (the list is in apps/kinvis/CMakeLists.txt; web/study/embed.cmake writes them).
const std::vector<StudyWebFile>& studyWebFiles();

/// Manifest file name inside a study directory.
inline constexpr const char* kStudyManifestName = "study.json";

/// The manifest as JSON: the analysis fields plus what the page needs (stimulus paths per data
/// set and condition, task texts). `stimuli(datasetId, condition)` gives a path relative to DIR.
nlohmann::json manifestToJson(
    const StudyManifest& manifest,
    const std::function<std::string(const std::string&, const std::string&)>& stimuli);
/// Reads a manifest back; InputError(path, field, ...) when a field is missing or wrong.
StudyManifest manifestFromJson(const nlohmann::json& j, const std::string& path);
/// Reads DIR/study.json or a .json path.
StudyManifest readManifest(const std::string& path);

/// `kinvis study generate` (needs the renderer).
void addStudyGenerateCommand(CLI::App& study);
/// The appearance options `study generate` takes, by schema name (as `render` spells, checks and
/// parses them): colour modes, particle colour, shape and size, background, surface colour, Gooch.
const std::vector<std::string>& studyAppearanceOptions();
/// Adds them to a command, set into `options` (render.style, render.scene) through the schema.
void addStudyAppearanceOptions(CLI::App& command, JobOptions& options);
/// The study's particle diameter in pixels when --particle-size is not given.
inline constexpr float kStudyParticleSize = 3;
/// `kinvis study analyze`.
void addStudyAnalyzeCommand(CLI::App& study);
/// `kinvis study serve`.
void addStudyServeCommand(CLI::App& study);

}  // namespace kinvis::app
