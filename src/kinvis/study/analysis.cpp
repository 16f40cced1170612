#include "kinvis/study/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "kinvis/core/error.hpp"

namespace kinvis {

double TaskCounts::share(int task) const {
  return total[task] > 0 ? double(correct[task]) / total[task]
                         : std::numeric_limits<double>::quiet_NaN();
}

namespace {

void add(TaskCounts& c, int task, bool correct) {
  c.total[task] += 1;
  c.total[2] += 1;
  c.correct[task] += correct ? 1 : 0;
  c.correct[2] += correct ? 1 : 0;
}

TimeStats timeStats(std::vector<double> seconds, int timedOut) {
  TimeStats s;
  s.timedOut = timedOut;
  s.answered = int(seconds.size());
  if (seconds.empty()) return s;
  std::sort(seconds.begin(), seconds.end());
  const size_t n = seconds.size();
  s.median = n % 2 ? seconds[n / 2] : 0.5 * (seconds[n / 2 - 1] + seconds[n / 2]);
  for (double x : seconds) s.mean += x / double(n);
  return s;
}

}  // namespace

StudyAnalysis analyzeStudy(const StudyManifest& manifest, const std::vector<StudyAnswer>& answers,
                           const AnalysisOptions& options) {
  StudyAnalysis r;
  r.conditions = manifest.conditions;
  r.rule = options.rule;
  r.pairBy = options.pairBy;
  r.treatment = options.treatment;
  r.control = options.control;
  const size_t nc = manifest.conditions.size(), nd = manifest.datasets.size();
  r.byCondition.assign(nc, {});
  for (const StudyDataset& d : manifest.datasets) r.datasetIds.push_back(d.id);
  r.byDataset.assign(nd, std::vector<TaskCounts>(nc));
  std::vector<std::vector<std::vector<double>>> seconds(nc, std::vector<std::vector<double>>(2));
  std::vector<std::vector<int>> timeouts(nc, std::vector<int>(2, 0));
  // Per participant and condition, for the participant pairing.
  std::map<int, std::vector<TaskCounts>> byParticipant;
  std::set<std::tuple<std::string, std::string, int>> seen;
  std::set<std::string> sessions;
  int duplicates = 0;

  for (const StudyAnswer& a : answers) {
    if (a.practice) continue;
    const std::string where = "line " + std::to_string(a.line);
    const int d = manifest.datasetIndex(a.dataset);
    if (d < 0)
      throw InputError(a.source, where,
                       "data set '" + a.dataset + "' is not in the study manifest");
    const int c = manifest.conditionIndex(a.condition);
    if (c < 0)
      throw InputError(a.source, where,
                       "condition '" + a.condition + "' is not in the study manifest");
    const int task = a.task == StudyTask::Max ? 0 : 1;
    if (!seen.insert({a.session, a.dataset, task}).second) {
      ++duplicates;
      continue;
    }
    sessions.insert(a.session);
    const bool correct =
        a.answered && isCorrectClick(manifest.datasets[size_t(d)], a.task,
                                     manifest.framing.groundFromPixel(a.click), options.rule);
    add(r.byCondition[size_t(c)], task, correct);
    add(r.byDataset[size_t(d)][size_t(c)], task, correct);
    auto& perCondition = byParticipant[a.participant];
    perCondition.resize(nc);
    add(perCondition[size_t(c)], task, correct);
    if (a.answered)
      seconds[size_t(c)][size_t(task)].push_back(a.timeMs / 1000.0);
    else
      timeouts[size_t(c)][size_t(task)] += 1;
    ++r.answers;
  }
  if (duplicates > 0)
    r.warnings.push_back(
        std::to_string(duplicates) +
        " answers repeated for the same session, data set and task were counted once "
        "(was a results file given twice?)");
  r.participants = int(byParticipant.size());
  r.sessions = int(sessions.size());
  r.times.assign(nc, std::vector<TimeStats>(2));
  for (size_t c = 0; c < nc; ++c)
    for (int t = 0; t < 2; ++t)
      r.times[c][size_t(t)] = timeStats(seconds[c][size_t(t)], timeouts[c][size_t(t)]);

  const int ct = manifest.conditionIndex(options.treatment),
            cc = manifest.conditionIndex(options.control);
  r.hasTest = ct >= 0 && cc >= 0 && ct != cc;
  if (!r.hasTest) return r;
  std::vector<double> treated, control;
  int dropped = 0;
  auto addPair = [&](const TaskCounts& a, const TaskCounts& b, int task) {
    if (a.total[task] == 0 || b.total[task] == 0) {
      ++dropped;
      return;
    }
    treated.push_back(a.share(task));
    control.push_back(b.share(task));
  };
  if (options.pairBy == PairBy::DatasetTask) {
    for (size_t d = 0; d < nd; ++d)
      for (int task = 0; task < 2; ++task)
        addPair(r.byDataset[d][size_t(ct)], r.byDataset[d][size_t(cc)], task);
  } else {
    for (const auto& [participant, counts] : byParticipant)
      addPair(counts[size_t(ct)], counts[size_t(cc)], 2);
  }
  if (dropped > 0)
    r.warnings.push_back(std::to_string(dropped) + " pairs without answers in both " +
                         options.treatment + " and " + options.control +
                         " were left out of the t-test");
  r.test = pairedTTest(treated, control);
  return r;
}

namespace {

std::string countText(const TaskCounts& c, int task) {
  char buffer[64];
  if (c.total[task] == 0) return "-";
  std::snprintf(buffer, sizeof buffer, "%d (%.0f%%)", c.correct[task], 100.0 * c.share(task));
  return buffer;
}

std::string pad(const std::string& s, size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string pValue(double p) {
  char buffer[64];
  if (std::isnan(p)) return "undefined";
  if (p != 0 && p < 1e-4)
    std::snprintf(buffer, sizeof buffer, "%.2e", p);
  else
    std::snprintf(buffer, sizeof buffer, "%.5f", p);
  return buffer;
}

}  // namespace

std::string formatAnalysis(const StudyAnalysis& a) {
  std::string out;
  char line[512];
  std::snprintf(
      line, sizeof line,
      "%d participants (%d sessions), %zu data sets, %d answers; correct = %s\n\n", a.participants,
      a.sessions, a.datasetIds.size(), a.answers,
      a.rule.kind == ScoringRule::Kind::Basin
          ? "in the basin of the true extremum (closer to it than to any other peak or valley)"
          : ("within " + a.rule.text() + " of the true extremum").c_str());
  out += line;

  // Table I: the paper's layout when the study is kinetic vs static, else one column per condition.
  std::vector<int> order;
  std::vector<std::string> headers;
  const bool paperLayout =
      a.conditions.size() == 2 && a.hasTest && a.treatment == "kinetic" && a.control == "static";
  if (paperLayout) {
    const bool kineticFirst = a.conditions[0] == "kinetic";
    order = {kineticFirst ? 0 : 1, kineticFirst ? 1 : 0};
    headers = {"Num. Correct w/ KV", "Num. Correct w/o KV"};
  } else {
    for (size_t c = 0; c < a.conditions.size(); ++c) order.push_back(int(c));
    for (int c : order) headers.push_back("Num. Correct " + a.conditions[size_t(c)]);
  }
  out += pad("Task", 12);
  for (const std::string& h : headers) out += pad(h, 22);
  out += "\n";
  const char* taskNames[3] = {"Find Max", "Find Min", "Combined"};
  for (int t = 0; t < 3; ++t) {
    out += pad(taskNames[t], 12);
    for (int c : order) out += pad(countText(a.byCondition[size_t(c)], t), 22);
    out += "\n";
  }
  out += "\n";

  if (a.hasTest) {
    std::snprintf(
        line, sizeof line,
        "Paired t-test, %s vs %s, pairs = %s (n = %d): t = %.2f, df = %d, one-sided p = %s "
        "(two-sided p = %s; mean difference %+.3f)\n\n",
        a.treatment.c_str(), a.control.c_str(),
        a.pairBy == PairBy::DatasetTask ? "data set x task" : "participant", a.test.n, a.test.t,
        int(a.test.df), pValue(a.test.pOneSided).c_str(), pValue(a.test.pTwoSided).c_str(),
        a.test.meanDiff);
    out += line;
  } else {
    out += "No t-test: the study does not have both conditions '" + a.treatment + "' and '" +
           a.control + "'\n\n";
  }

  out += "Accuracy by data set (correct / answers)\n" + pad("data set", 10);
  for (int c : order)
    out += pad(a.conditions[size_t(c)] + " max", 13) + pad("min", 9) + pad("all", 8);
  out += "\n";
  for (size_t d = 0; d < a.datasetIds.size(); ++d) {
    out += pad(a.datasetIds[d], 10);
    for (int c : order) {
      const TaskCounts& k = a.byDataset[d][size_t(c)];
      auto frac = [&](int t) {
        return std::to_string(k.correct[t]) + "/" + std::to_string(k.total[t]);
      };
      char pct[16] = "-";
      if (k.total[2] > 0) std::snprintf(pct, sizeof pct, "%.0f%%", 100.0 * k.share(2));
      out += pad(frac(0), 13) + pad(frac(1), 9) + pad(pct, 8);
    }
    out += "\n";
  }
  out +=
      "\nTime to answer (seconds from stimulus onset: median / mean of answered clicks, "
      "timeouts)\n";
  out += pad("condition", 12) + pad("max", 22) + pad("min", 22) + "\n";
  for (int c : order) {
    out += pad(a.conditions[size_t(c)], 12);
    for (int t = 0; t < 2; ++t) {
      const TimeStats& s = a.times[size_t(c)][size_t(t)];
      std::snprintf(line, sizeof line, "%.2f / %.2f, %d", s.median, s.mean, s.timedOut);
      out += pad(line, 22);
    }
    out += "\n";
  }
  for (const std::string& w : a.warnings) out += "warning: " + w + "\n";
  return out;
}

}  // namespace kinvis
