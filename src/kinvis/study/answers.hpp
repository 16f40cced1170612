#pragma once
// The answers a study page records, one CSV row per click (or per missed click at the timeout),
// and the study manifest the analysis needs (what study.json holds, as plain data).
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/study/assignment.hpp"
#include "kinvis/study/framing.hpp"
#include "kinvis/study/scoring.hpp"
#include "kinvis/study/study_datasets.hpp"

namespace kinvis {

/// The CSV header the page writes and the analysis reads, in this column order:
/// participant (number typed in), session (random id of one page run), trial (1-based, in
/// presentation order; practice trials count separately), practice (0/1), dataset (id),
/// condition, task (max|min), px, py (click in image pixels from the top-left; empty when
/// timed out), x, y (the ground point the page computed; informational), time_ms (from stimulus
/// onset to the click or the timeout), timed_out (0/1).
const std::string& answersCsvHeader();

/// One row of a results CSV.
struct StudyAnswer {
  std::string source;  ///< file it came from
  int line = 0;        ///< line in that file
  int participant = 0;
  std::string session;
  int trial = 0;
  bool practice = false;
  std::string dataset, condition;
  StudyTask task = StudyTask::Max;
  bool answered = false;  ///< false: timed out before this click
  PixelPoint click;       ///< valid when answered
  double timeMs = 0;
};

/// Parses a results CSV; any malformed row is an InputError naming source and line.
std::vector<StudyAnswer> parseAnswersCsv(const std::string& text, const std::string& source);

/// Everything about a generated study that the page and the analysis need.
struct StudyManifest {
  uint64_t seed = 1;
  double seconds = 30;                  ///< viewing time per trial, and video length
  std::vector<std::string> conditions;  ///< e.g. static, kinetic
  StudyFraming framing;
  StudyDatasetOptions datasetOptions;
  std::vector<StudyDataset> datasets;
  StudyDataset practice;
  StudyAssignment assignment;
  ScoringRule scoring;  ///< the rule analyze uses unless told otherwise
  /// Index of the data set with that id, or -1.
  int datasetIndex(const std::string& id) const;
  /// Index of the condition with that name, or -1.
  int conditionIndex(const std::string& name) const;
};

}  // namespace kinvis
