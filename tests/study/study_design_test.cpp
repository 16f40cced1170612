// The study's design: the generated height fields keep the 2x rule with their true extremes, the
// assignment is counterbalanced, the pixel <-> ground map inverts, the basin rule is right.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "kinvis/core/error.hpp"
#include "kinvis/study/assignment.hpp"
#include "kinvis/study/scoring.hpp"
#include "kinvis/study/study_datasets.hpp"

namespace kinvis {
namespace {

TEST(StudyDatasets, TallestAndDeepestAreTwiceEveryOtherAndAreTheTrueExtremes) {
  for (uint64_t seed : {1ull, 77ull}) {
    const std::vector<StudyDataset> all = makeStudyDatasets(14, seed, {});
    ASSERT_EQ(all.size(), 14u);
    std::set<std::string> specs;
    for (const StudyDataset& d : all) {
      SCOPED_TRACE(d.spec);
      specs.insert(d.spec);
      EXPECT_EQ(d.info.bumps.size(), 6u);
      EXPECT_LE(d.peakRatio, 0.5);
      EXPECT_LE(d.valleyRatio, 0.5);
      // Independently, on a finer grid than the generator's: the highest local maximum is the
      // recorded max, every other peak is at most half as high; the same for the valleys.
      std::vector<SurfaceExtremum> maxima, minima;
      findSurfaceExtrema(d.info, 400, maxima, minima);
      const double sigmaMax = d.info.bumps[0].sigma, sigmaMin = d.info.bumps[1].sigma;
      int peaks = 0, valleys = 0;
      for (const SurfaceExtremum& e : maxima) {
        EXPECT_LE(e.z, d.max.z + 1e-12);
        const double dist = std::hypot(e.at.x - d.max.at.x, e.at.y - d.max.at.y);
        if (dist < 0.01) continue;
        if (e.z > 0.01 * d.max.z) ++peaks;
        if (dist > sigmaMax) {
          EXPECT_LE(e.z, 0.5 * d.max.z);
        }
      }
      for (const SurfaceExtremum& e : minima) {
        EXPECT_GE(e.z, d.min.z - 1e-12);
        const double dist = std::hypot(e.at.x - d.min.at.x, e.at.y - d.min.at.y);
        if (dist < 0.01) continue;
        if (e.z < 0.01 * d.min.z) ++valleys;
        if (dist > sigmaMin) {
          EXPECT_GE(e.z, 0.5 * d.min.z);
        }
      }
      EXPECT_EQ(peaks, 2);    // the two smaller peaks
      EXPECT_EQ(valleys, 2);  // the two shallower valleys
      EXPECT_NEAR(d.max.z, d.info.heightAt(d.max.at.x, d.max.at.y), 1e-12);
      EXPECT_GT(d.max.z, 0);
      EXPECT_LT(d.min.z, 0);
      EXPECT_LT(std::hypot(d.max.at.x - d.info.bumps[0].center.x(),
                           d.max.at.y - d.info.bumps[0].center.y()),
                0.01);
    }
    EXPECT_EQ(specs.size(), 14u);  // all different
  }
  // Deterministic, and the practice set is none of the study's.
  EXPECT_EQ(makeStudyDatasets(3, 5, {})[2].spec, makeStudyDatasets(3, 5, {})[2].spec);
  const StudyDataset practice = makePracticeDataset(5, {});
  for (const StudyDataset& d : makeStudyDatasets(14, 5, {})) EXPECT_NE(d.spec, practice.spec);
}

TEST(StudyAssignment, CounterbalancedLatinSquare) {
  struct Case {
    int participants, datasets, conditions;
  };
  for (const Case c :
       {Case{22, 14, 2}, Case{6, 5, 3}, Case{4, 2, 2}, Case{7, 9, 2}, Case{3, 1, 3}}) {
    SCOPED_TRACE(std::to_string(c.participants) + " x " + std::to_string(c.datasets) + " x " +
                 std::to_string(c.conditions));
    const StudyAssignment a = makeAssignment(c.participants, c.datasets, c.conditions, 11);
    ASSERT_EQ(int(a.participants.size()), c.participants);
    std::set<std::vector<int>> orders;
    for (const auto& trials : a.participants) {
      ASSERT_EQ(int(trials.size()), c.datasets);
      std::set<int> seen;
      std::vector<int> perCondition(size_t(c.conditions), 0), order;
      for (const AssignedTrial& t : trials) {
        seen.insert(t.dataset);
        order.push_back(t.dataset);
        ASSERT_GE(t.condition, 0);
        ASSERT_LT(t.condition, c.conditions);
        perCondition[size_t(t.condition)] += 1;
      }
      EXPECT_EQ(int(seen.size()), c.datasets);  // every data set exactly once
      for (int n : perCondition) {              // conditions balanced within the session
        EXPECT_GE(n, c.datasets / c.conditions);
        EXPECT_LE(n, (c.datasets + c.conditions - 1) / c.conditions);
      }
      orders.insert(order);
    }
    // Each block of C participants sees every data set once in every condition.
    for (int block = 0; block + c.conditions <= c.participants; block += c.conditions)
      for (int d = 0; d < c.datasets; ++d) {
        std::set<int> conditions;
        for (int p = block; p < block + c.conditions; ++p)
          for (const AssignedTrial& t : a.participants[size_t(p)])
            if (t.dataset == d) conditions.insert(t.condition);
        EXPECT_EQ(int(conditions.size()), c.conditions);
      }
    if (c.datasets >= 5) {
      EXPECT_GT(orders.size(), 1u);  // orders are shuffled per participant
    }
  }
  // The paper's design: 22 participants, 14 data sets, 2 conditions -> 154 per condition.
  const StudyAssignment paper = makeAssignment(22, 14, 2, 3);
  int kinetic = 0;
  for (const auto& trials : paper.participants)
    for (const AssignedTrial& t : trials) kinetic += t.condition == 1;
  EXPECT_EQ(kinetic, 154);
  // Deterministic per seed.
  EXPECT_EQ(makeAssignment(5, 6, 2, 9).participants[3][2].dataset,
            makeAssignment(5, 6, 2, 9).participants[3][2].dataset);
}

TEST(StudyFraming, PixelGroundRoundTripAndOrientation) {
  const StudyFraming f = frameSquare(2.0, 0.02, 320, 160);
  EXPECT_NEAR(f.yMax - f.yMin, 2.08, 1e-12);
  EXPECT_NEAR((f.xMax - f.xMin) / (f.yMax - f.yMin), 2.0, 1e-12);  // square world pixels
  const GroundPoint topLeft = f.groundFromPixel({0, 0});
  EXPECT_DOUBLE_EQ(topLeft.x, f.xMin);
  EXPECT_DOUBLE_EQ(topLeft.y, f.yMax);  // image top = +y
  const GroundPoint centre = f.groundFromPixel({160, 80});
  EXPECT_NEAR(centre.x, 0, 1e-12);
  EXPECT_NEAR(centre.y, 0, 1e-12);
  for (const GroundPoint g : {GroundPoint{0.3, -0.7}, GroundPoint{-1, 1}}) {
    const GroundPoint back = f.groundFromPixel(f.pixelFromGround(g));
    EXPECT_NEAR(back.x, g.x, 1e-12);
    EXPECT_NEAR(back.y, g.y, 1e-12);
  }
}

TEST(StudyScoring, BasinRadiusAndSigmaRules) {
  const StudyDataset d = makeStudyDatasets(1, 4, {})[0];
  const ScoringRule basin;
  EXPECT_TRUE(isCorrectClick(d, StudyTask::Max, d.max.at, basin));
  EXPECT_TRUE(isCorrectClick(d, StudyTask::Min, d.min.at, basin));
  EXPECT_FALSE(isCorrectClick(d, StudyTask::Max, d.min.at, basin));
  EXPECT_FALSE(isCorrectClick(d, StudyTask::Min, d.max.at, basin));
  for (size_t k = 2; k < d.info.bumps.size(); ++k) {
    const Vec2f c = d.info.bumps[k].center;
    EXPECT_FALSE(isCorrectClick(d, StudyTask::Max, {c.x(), c.y()}, basin));
    // Just on either side of the perpendicular bisector between the true peak and bump k.
    const double mx = 0.5 * (c.x() + d.max.at.x), my = 0.5 * (c.y() + d.max.at.y);
    const double ux = d.max.at.x - c.x(), uy = d.max.at.y - c.y(), len = std::hypot(ux, uy);
    const GroundPoint nearPeak{mx + 0.01 * ux / len, my + 0.01 * uy / len};
    const GroundPoint nearOther{mx - 0.01 * ux / len, my - 0.01 * uy / len};
    EXPECT_FALSE(isCorrectClick(d, StudyTask::Max, nearOther, basin));
    // nearPeak is closer to the peak than to bump k; it is correct unless a third bump is nearer.
    bool otherNearer = false;
    for (size_t j = 1; j < d.info.bumps.size(); ++j)
      otherNearer = otherNearer || std::hypot(nearPeak.x - d.info.bumps[j].center.x(),
                                              nearPeak.y - d.info.bumps[j].center.y()) <
                                       std::hypot(nearPeak.x - d.max.at.x, nearPeak.y - d.max.at.y);
    EXPECT_EQ(isCorrectClick(d, StudyTask::Max, nearPeak, basin), !otherNearer);
  }
  const ScoringRule radius = parseScoringRule("radius=0.1", "--rule");
  EXPECT_TRUE(isCorrectClick(d, StudyTask::Max, {d.max.at.x + 0.099, d.max.at.y}, radius));
  EXPECT_FALSE(isCorrectClick(d, StudyTask::Max, {d.max.at.x + 0.101, d.max.at.y}, radius));
  const ScoringRule sigma = parseScoringRule("sigma=1", "--rule");
  const double s = d.info.bumps[1].sigma;
  EXPECT_TRUE(isCorrectClick(d, StudyTask::Min, {d.min.at.x, d.min.at.y + 0.98 * s}, sigma));
  EXPECT_FALSE(isCorrectClick(d, StudyTask::Min, {d.min.at.x, d.min.at.y + 1.02 * s}, sigma));
  EXPECT_EQ(radius.text(), "radius=0.1");
  EXPECT_EQ(parseScoringRule("basin", "--rule").text(), "basin");
  for (const char* bad :
       {"", "radius", "radius=0", "radius=-1", "sigma=x", "nearest", "radius=1e999"})
    EXPECT_THROW(parseScoringRule(bad, "--rule"), InputError) << bad;
}

}  // namespace
}  // namespace kinvis
