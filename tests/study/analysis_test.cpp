// Analysis of synthetic results with a known effect: Table I counts, the t statistic of a
// hand-worked example, per-data-set accuracy, timeouts, duplicates, CSV errors and the plot.
#include "kinvis/study/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "kinvis/core/error.hpp"
#include "kinvis/study/plot.hpp"

namespace kinvis {
namespace {

StudyManifest smallStudy() {
  StudyManifest m;
  m.conditions = {"static", "kinetic"};
  m.framing = frameSquare(2.0, 0.02, 200, 200);
  m.datasets = makeStudyDatasets(2, 21, {});
  m.assignment = makeAssignment(4, 2, 2, 21);  // each data set seen twice in each condition
  return m;
}

// Wanted share correct per (data set, condition, task): kinetic {d1: 1, 1; d2: 1, 0.5},
// static {d1: 0.5, 0; d2: 1, 0}. Pairs kinetic - static (d1 max, d1 min, d2 max, d2 min) are
// d = {0.5, 1, 0, 0.5}: mean 0.5, squared deviations 0 + 0.25 + 0.25 + 0 = 0.5, sd =
// sqrt(0.5 / 3) = 0.408248, se = sd / 2 = 0.204124, t = 0.5 / se = sqrt(6) = 2.449490, df = 3;
// one-sided p (df 3: P(|T| < t) = 2/pi (th + sin th cos th), th = atan(t / sqrt 3)) = 0.045858.
std::vector<StudyAnswer> knownEffect(const StudyManifest& m) {
  const std::map<std::string, double> want = {{"d01/kinetic/max", 1},  {"d01/kinetic/min", 1},
                                              {"d02/kinetic/max", 1},  {"d02/kinetic/min", 0.5},
                                              {"d01/static/max", 0.5}, {"d01/static/min", 0},
                                              {"d02/static/max", 1},   {"d02/static/min", 0}};
  std::map<std::string, int> seen;
  std::vector<StudyAnswer> out;
  int line = 2;
  for (size_t p = 0; p < m.assignment.participants.size(); ++p) {
    int trial = 0;
    for (const AssignedTrial& t : m.assignment.participants[p]) {
      const StudyDataset& d = m.datasets[size_t(t.dataset)];
      ++trial;
      for (StudyTask task : {StudyTask::Max, StudyTask::Min}) {
        const std::string key = d.id + "/" + m.conditions[size_t(t.condition)] + "/" +
                                (task == StudyTask::Max ? "max" : "min");
        const int k = seen[key]++;  // 0 or 1: the first / second participant with this cell
        const bool correct = want.at(key) == 1 || (want.at(key) == 0.5 && k == 0);
        StudyAnswer a;
        a.source = "synthetic.csv";
        a.line = line++;
        a.participant = int(p) + 1;
        a.session = std::string("s").append(std::to_string(p));
        a.trial = trial;
        a.dataset = d.id;
        a.condition = m.conditions[size_t(t.condition)];
        a.task = task;
        // Right: the true extremum; wrong: the opposite extremum (never in the right basin).
        const SurfaceExtremum& right = task == StudyTask::Max ? d.max : d.min;
        const SurfaceExtremum& wrong = task == StudyTask::Max ? d.min : d.max;
        a.answered = true;
        a.click = m.framing.pixelFromGround(correct ? right.at : wrong.at);
        a.timeMs = 1000.0 * (task == StudyTask::Max ? 2 + p : 5 + p);
        if (!correct && key == "d02/kinetic/min")
          a.answered = false, a.timeMs = 30000;  // a timeout
        out.push_back(a);
      }
    }
  }
  return out;
}

TEST(StudyAnalysis, KnownEffectGivesTableIAndTheHandWorkedT) {
  const StudyManifest m = smallStudy();
  const StudyAnalysis a = analyzeStudy(m, knownEffect(m), {});
  ASSERT_EQ(a.conditions.size(), 2u);
  const TaskCounts& kinetic = a.byCondition[1];
  const TaskCounts& still = a.byCondition[0];
  EXPECT_EQ(kinetic.correct[0], 4);
  EXPECT_EQ(kinetic.correct[1], 3);
  EXPECT_EQ(kinetic.correct[2], 7);
  EXPECT_EQ(still.correct[0], 3);
  EXPECT_EQ(still.correct[1], 0);
  EXPECT_EQ(still.correct[2], 3);
  for (int t = 0; t < 2; ++t) {
    EXPECT_EQ(kinetic.total[t], 4);
    EXPECT_EQ(still.total[t], 4);
  }
  EXPECT_EQ(a.participants, 4);
  EXPECT_EQ(a.answers, 16);
  ASSERT_TRUE(a.hasTest);
  EXPECT_EQ(a.test.n, 4);
  EXPECT_EQ(a.test.df, 3);
  EXPECT_NEAR(a.test.t, std::sqrt(6.0), 1e-9);
  EXPECT_NEAR(a.test.pOneSided, 0.045858, 1e-5);
  // Per data set and timing.
  EXPECT_EQ(a.byDataset[1][1].correct[1], 1);
  EXPECT_EQ(a.byDataset[1][1].total[1], 2);
  EXPECT_EQ(a.times[1][1].timedOut, 1);
  EXPECT_EQ(a.times[1][1].answered, 3);
  EXPECT_EQ(a.times[0][0].answered, 4);
  EXPECT_NEAR(a.times[0][0].mean, 3.5, 1e-9);  // max answered at 2, 3, 4, 5 s
  // The report has the paper's layout.
  const std::string text = formatAnalysis(a);
  EXPECT_NE(text.find("Num. Correct w/ KV"), std::string::npos) << text;
  EXPECT_NE(text.find("Find Max    4 (100%)"), std::string::npos) << text;
  EXPECT_NE(text.find("Combined    7 (88%)"), std::string::npos) << text;
  EXPECT_NE(text.find("t = 2.45, df = 3, one-sided p = 0.04586"), std::string::npos) << text;
}

TEST(StudyAnalysis, PairByParticipantDuplicatesAndUnknownNames) {
  const StudyManifest m = smallStudy();
  std::vector<StudyAnswer> answers = knownEffect(m);
  AnalysisOptions byParticipant;
  byParticipant.pairBy = PairBy::Participant;
  const StudyAnalysis p = analyzeStudy(m, answers, byParticipant);
  EXPECT_EQ(p.test.n, 4);
  EXPECT_GT(p.test.meanDiff, 0);
  // The same answers twice (a file given twice) count once, with a warning.
  std::vector<StudyAnswer> twice = answers;
  twice.insert(twice.end(), answers.begin(), answers.end());
  const StudyAnalysis t = analyzeStudy(m, twice, {});
  EXPECT_EQ(t.byCondition[1].correct[2], 7);
  ASSERT_EQ(t.warnings.size(), 1u);
  // Practice answers are ignored; unknown data sets are input errors.
  answers[0].practice = true;
  answers[0].dataset = "practice";
  EXPECT_EQ(analyzeStudy(m, answers, {}).answers, 15);
  answers[1].dataset = "d99";
  EXPECT_THROW(analyzeStudy(m, answers, {}), InputError);
}

TEST(StudyAnswers, CsvRoundTripAndErrorsNameTheLine) {
  const std::string header = answersCsvHeader() + "\n";
  const auto ok = parseAnswersCsv(header +
                                      "3,abc123,1,0,d01,kinetic,max,10.5,20.25,0.1,0.2,1234,0\n"
                                      "3,abc123,1,0,d01,kinetic,min,,,,,30000,1\r\n\n",
                                  "r.csv");
  ASSERT_EQ(ok.size(), 2u);
  EXPECT_EQ(ok[0].participant, 3);
  EXPECT_DOUBLE_EQ(ok[0].click.px, 10.5);
  EXPECT_DOUBLE_EQ(ok[0].click.py, 20.25);
  EXPECT_EQ(ok[1].task, StudyTask::Min);
  EXPECT_FALSE(ok[1].answered);
  const char* bad[] = {
      "3,abc,1,0,d01,kinetic,middle,1,1,0,0,10,0\n", "3,abc,1,0,d01,kinetic,max,1,1,0,0,10\n",
      "x,abc,1,0,d01,kinetic,max,1,1,0,0,10,0\n",    "3,a b,1,0,d01,kinetic,max,1,1,0,0,10,0\n",
      "3,abc,1,0,d01,kinetic,max,,,,,10,0\n",        "3,abc,1,0,d01,kinetic,max,1,1,0,0,-5,0\n"};
  for (const char* row : bad) {
    try {
      parseAnswersCsv(header + "3,abc,1,0,d01,kinetic,max,1,1,0,0,10,0\n" + row, "r.csv");
      ADD_FAILURE() << "accepted: " << row;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("r.csv:line 3: ", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(parseAnswersCsv("a,b,c\n", "r.csv"), InputError);
  EXPECT_THROW(parseAnswersCsv("", "r.csv"), InputError);
}

TEST(StudyPlot, BarHeightsFollowTheShares) {
  const StudyManifest m = smallStudy();
  const StudyAnalysis a = analyzeStudy(m, knownEffect(m), {});
  const AccuracyPlot plot = plotAccuracy(a, 480, 300);
  ASSERT_EQ(plot.bars.size(), 6u);
  const int full = plot.baselineY - plot.fullY;
  for (const PlotBar& bar : plot.bars) {
    SCOPED_TRACE("condition " + std::to_string(bar.condition) + " task " +
                 std::to_string(bar.task));
    EXPECT_NEAR(bar.share, a.byCondition[size_t(bar.condition)].share(bar.task), 1e-12);
    EXPECT_NEAR(double(bar.y1 - bar.y0) / full, bar.share, 1.0 / full);
    const int x = (bar.x0 + bar.x1) / 2 - 4;  // left of the data-set dots of the Combined bars
    if (bar.share > 0) {
      EXPECT_EQ(plot.canvas.at(bar.x0 + 1, bar.y1 - 1), bar.color);
      EXPECT_EQ(plot.canvas.at(bar.x0 + 1, bar.y0), bar.color);
    }
    EXPECT_NE(plot.canvas.at(x, bar.y0 - 1), bar.color);  // nothing of the bar above its top
  }
  // Kinetic (orange) and static (blue) bars differ in colour; the static min bar is empty.
  EXPECT_NE(plot.bars[0].color, plot.bars[1].color);
}

}  // namespace
}  // namespace kinvis
