#pragma once
// Analysis of a depth study (Sec. VII, Table I): correct answers with and without kinetic
// visualization for max, min and combined, the paired t-test, per-data-set accuracy and time to
// answer.
#include <string>
#include <vector>

#include "kinvis/study/answers.hpp"
#include "kinvis/study/student_t.hpp"

namespace kinvis {

/// What the paired t-test pairs.
enum class PairBy {
  DatasetTask,  ///< the paper's "matching shape": one pair per data set and task (14 x 2 = 28, df
                ///< 27)
  Participant,  ///< one pair per participant: their share correct in each condition
};

/// Settings of analyzeStudy.
struct AnalysisOptions {
  ScoringRule rule;  ///< correctness rule
  std::string treatment =
      "kinetic";  ///< condition expected to be better (the one-sided alternative)
  std::string control = "static";
  PairBy pairBy = PairBy::DatasetTask;
};

/// Correct / total answers; index 0 max, 1 min, 2 combined.
struct TaskCounts {
  int correct[3] = {0, 0, 0};
  int total[3] = {0, 0, 0};
  /// correct / total in [0, 1], or NaN when there are no answers.
  double share(int task) const;
};

/// Time to answer of one condition and task, seconds from stimulus onset.
struct TimeStats {
  int answered = 0, timedOut = 0;
  double median = 0, mean = 0;  ///< over answered clicks (0 when none)
};

/// The whole result.
struct StudyAnalysis {
  std::vector<std::string> conditions;  ///< the manifest's, in its order
  std::vector<TaskCounts> byCondition;  ///< [condition]
  std::vector<std::string> datasetIds;
  std::vector<std::vector<TaskCounts>> byDataset;  ///< [dataset][condition]
  std::vector<std::vector<TimeStats>> times;       ///< [condition][task 0 max, 1 min]
  int participants = 0, sessions = 0, answers = 0;
  bool hasTest = false;  ///< treatment and control are both conditions of the study
  std::string treatment, control;
  PairBy pairBy = PairBy::DatasetTask;
  PairedTTest test;
  ScoringRule rule;
  std::vector<std::string> warnings;  ///< e.g. duplicate answers that were dropped
};

/// Scores every non-practice answer against the manifest's ground truth. Answers naming an
/// unknown data set or condition are an InputError (file:line); an answer repeated for the same
/// session, data set and task (the same file given twice) is counted once, with a warning.
StudyAnalysis analyzeStudy(const StudyManifest& manifest, const std::vector<StudyAnswer>& answers,
                           const AnalysisOptions& options);

/// The text report: Table I, the t-test, accuracy by data set, time to answer.
std::string formatAnalysis(const StudyAnalysis& analysis);

}  // namespace kinvis
