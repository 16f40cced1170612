// kinvis study analyze DIR/results/*.csv: Table I, the paired t-test, accuracy by data set, time
// to answer, and a PNG plot (Sec. VII).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cmd_study.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/study/analysis.hpp"
#include "kinvis/study/plot.hpp"
#ifdef KINVIS_HAVE_RENDER
#include "kinvis/render/image.hpp"
#endif

namespace kinvis::app {

namespace {

namespace fs = std::filesystem;

struct AnalyzeCli {
  std::vector<std::string> files;
  std::string manifest;  // "" = the study directory above the first results file
  std::string rule;      // "" = the manifest's
  std::string treatment = "kinetic", control = "static";
  std::string pairBy = "dataset-task";
  std::string plot;  // "" = DIR/accuracy.png; "none" = no plot
  std::string json;
};

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the results file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The study directory of a results file: DIR/results/x.csv -> DIR (else the file's own directory).
fs::path studyDirOf(const std::string& file) {
  fs::path dir = fs::absolute(file).parent_path();
  if (!fs::exists(dir / kStudyManifestName) && fs::exists(dir.parent_path() / kStudyManifestName))
    return dir.parent_path();
  return dir;
}

nlohmann::json analysisJson(const StudyAnalysis& a) {
  auto counts = [](const TaskCounts& c) {
    return nlohmann::json{{"max", {{"correct", c.correct[0]}, {"answers", c.total[0]}}},
                          {"min", {{"correct", c.correct[1]}, {"answers", c.total[1]}}},
                          {"combined", {{"correct", c.correct[2]}, {"answers", c.total[2]}}}};
  };
  nlohmann::json conditions = nlohmann::json::object();
  for (size_t c = 0; c < a.conditions.size(); ++c) {
    conditions[a.conditions[c]] = counts(a.byCondition[c]);
    for (int t = 0; t < 2; ++t) {
      const TimeStats& s = a.times[c][size_t(t)];
      conditions[a.conditions[c]][t == 0 ? "max" : "min"]["time_s"] = {{"median", s.median},
                                                                       {"mean", s.mean},
                                                                       {"answered", s.answered},
                                                                       {"timed_out", s.timedOut}};
    }
  }
  nlohmann::json datasets = nlohmann::json::object();
  for (size_t d = 0; d < a.datasetIds.size(); ++d)
    for (size_t c = 0; c < a.conditions.size(); ++c)
      datasets[a.datasetIds[d]][a.conditions[c]] = counts(a.byDataset[d][c]);
  nlohmann::json j{{"participants", a.participants}, {"sessions", a.sessions},
                   {"answers", a.answers},           {"rule", a.rule.text()},
                   {"conditions", conditions},       {"datasets", datasets},
                   {"warnings", a.warnings}};
  if (a.hasTest) {
    auto finite = [](double x) {
      return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
    };
    j["t_test"] = {{"treatment", a.treatment},
                   {"control", a.control},
                   {"pairs", a.pairBy == PairBy::DatasetTask ? "dataset-task" : "participant"},
                   {"n", a.test.n},
                   {"t", finite(a.test.t)},
                   {"df", a.test.df},
                   {"p_one_sided", finite(a.test.pOneSided)},
                   {"p_two_sided", finite(a.test.pTwoSided)},
                   {"mean_difference", a.test.meanDiff},
                   {"defined", a.test.defined}};
  }
  return j;
}

void runAnalyze(const AnalyzeCli& cli) {
  if (cli.files.empty())
    throw InputError("FILES", "", "no results file given (expected DIR/results/*.csv)");
  const fs::path studyDir =
      cli.manifest.empty() ? studyDirOf(cli.files[0]) : fs::path(cli.manifest);
  const StudyManifest manifest = readManifest(studyDir.string());
  AnalysisOptions options;
  options.rule = cli.rule.empty() ? manifest.scoring : parseScoringRule(cli.rule, "--scoring");
  options.treatment = cli.treatment;
  options.control = cli.control;
  if (cli.pairBy != "dataset-task" && cli.pairBy != "participant")
    throw InputError("--pair-by", "", "'" + cli.pairBy + "': expected dataset-task or participant");
  options.pairBy = cli.pairBy == "participant" ? PairBy::Participant : PairBy::DatasetTask;
  std::vector<StudyAnswer> answers;
  for (const std::string& file : cli.files) {
    std::vector<StudyAnswer> some = parseAnswersCsv(readText(file), file);
    answers.insert(answers.end(), some.begin(), some.end());
  }
  const StudyAnalysis analysis = analyzeStudy(manifest, answers, options);
  std::fputs(formatAnalysis(analysis).c_str(), stdout);
  std::fflush(stdout);
  if (!cli.json.empty()) writeFileAtomic(cli.json, analysisJson(analysis).dump(1) + "\n");
  if (cli.plot == "none") return;
  const fs::path plotDir = fs::is_directory(studyDir) ? studyDir : studyDir.parent_path();
  const std::string plotPath = cli.plot.empty() ? (plotDir / "accuracy.png").string() : cli.plot;
#ifdef KINVIS_HAVE_RENDER
  const AccuracyPlot plot = plotAccuracy(analysis);
  Image image;
  image.width = plot.canvas.width;
  image.height = plot.canvas.height;
  image.rgb = plot.canvas.rgb;
  writePng(image, plotPath);
  log::info("plot written to " + plotPath);
#else
  if (!cli.plot.empty())
    throw InputError("--plot", "", "this kinvis was built without the renderer's PNG writer");
#endif
}

}  // namespace

void addStudyAnalyzeCommand(CLI::App& study) {
  auto cli = std::make_shared<AnalyzeCli>();
  CLI::App* cmd = study.add_subcommand(
      "analyze",
      "score a study's results: Table I, paired t-test, accuracy by data set, time, plot");
  cmd->add_option("files", cli->files, "results CSV files (DIR/results/*.csv)")->required();
  cmd->add_option("--manifest", cli->manifest,
                  "the study directory or its study.json (default: found from the files)");
  cmd->add_option(
      "--scoring", cli->rule,
      "correctness: basin (closer to the true extremum than to any other peak or valley), "
      "radius=R (world units) or sigma=K (bump widths); default: the manifest's");
  cmd->add_option("--treatment", cli->treatment,
                  "condition of the one-sided alternative (default kinetic)");
  cmd->add_option("--control", cli->control, "condition it is compared with (default static)");
  cmd->add_option(
      "--pair-by", cli->pairBy,
      "t-test pairs: dataset-task (the paper's, one per data set and task) or participant");
  cmd->add_option("--plot", cli->plot,
                  "PNG plot of accuracy by condition (default DIR/accuracy.png; none = no plot)");
  cmd->add_option("--json", cli->json, "also write the numbers as JSON");
  cmd->callback([cli] { runAnalyze(*cli); });
}

}  // namespace kinvis::app
