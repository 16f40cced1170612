// The Student t CDF through the regularized incomplete beta, against closed forms and tables.
#include "kinvis/study/student_t.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kinvis {
namespace {

// P(|T| < t) for integer df by the finite series of Abramowitz & Stegun 26.7.3 / 26.7.4, an
// independent check of the incomplete-beta route.
double twoSidedInner(double t, int df) {
  const double theta = std::atan(t / std::sqrt(double(df)));
  const double c2 = std::cos(theta) * std::cos(theta), s = std::sin(theta);
  if (df % 2 == 1) {
    double sum = 0, term = 1;
    if (df > 1) {
      sum = 1;
      for (int k = 3; k <= df - 2; k += 2) {
        term *= double(k - 1) / k * c2;
        sum += term;
      }
    }
    return 2 / M_PI * (theta + (df > 1 ? s * std::cos(theta) * sum : 0));
  }
  double sum = 1, term = 1;
  for (int k = 2; k <= df - 2; k += 2) {
    term *= double(k - 1) / k * c2;
    sum += term;
  }
  return s * sum;
}

TEST(StudentT, IncompleteBetaKnownValues) {
  for (double a : {0.5, 1.0, 2.5, 13.5})
    EXPECT_NEAR(regularizedIncompleteBeta(a, a, 0.5), 0.5, 1e-12);
  for (double x : {0.01, 0.3, 0.77, 0.999}) {
    EXPECT_NEAR(regularizedIncompleteBeta(1, 3.5, x), 1 - std::pow(1 - x, 3.5), 1e-12);
    EXPECT_NEAR(regularizedIncompleteBeta(2.5, 1, x), std::pow(x, 2.5), 1e-12);
    // I_x(a, b) = 1 - I_{1-x}(b, a)
    EXPECT_NEAR(regularizedIncompleteBeta(3.2, 0.7, x),
                1 - regularizedIncompleteBeta(0.7, 3.2, 1 - x), 1e-12);
  }
  EXPECT_EQ(regularizedIncompleteBeta(2, 3, 0), 0);
  EXPECT_EQ(regularizedIncompleteBeta(2, 3, 1), 1);
}

TEST(StudentT, CdfMatchesClosedForms) {
  for (double t : {-3.0, -0.7, 0.0, 0.4, 1.0, 2.5, 12.0}) {
    EXPECT_NEAR(studentTCdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-12);             // Cauchy
    EXPECT_NEAR(studentTCdf(t, 2), 0.5 + t / (2 * std::sqrt(t * t + 2)), 1e-12);  // df = 2
  }
  for (int df : {3, 4, 5, 10, 27, 28, 61})
    for (double t : {0.3, 1.0, 2.052, 3.95, 6.0}) {
      SCOPED_TRACE("df " + std::to_string(df) + " t " + std::to_string(t));
      EXPECT_NEAR(studentTCdf(t, df), 0.5 + 0.5 * twoSidedInner(t, df), 1e-11);
      EXPECT_NEAR(studentTCdf(-t, df), 1 - studentTCdf(t, df), 1e-12);
    }
}

TEST(StudentT, TableCriticalValuesAndThePapersTest) {
  // Two-sided 5% critical values from printed t tables.
  EXPECT_NEAR(studentTCdf(12.706, 1), 0.975, 1e-4);
  EXPECT_NEAR(studentTCdf(2.228, 10), 0.975, 1e-4);
  EXPECT_NEAR(studentTCdf(2.052, 27), 0.975, 1e-4);
  EXPECT_NEAR(studentTCdf(2.576, 1e7), 0.995, 1e-4);  // large df: the normal distribution
  // Sec. VII: t = 3.95 with 27 degrees of freedom, one-sided p = 0.00025.
  EXPECT_NEAR(1 - studentTCdf(3.95, 27), 0.00025, 0.00001);
}

TEST(StudentT, PairedTestHandWorked) {
  // d = a - b = {0.2, 0.3, 0.0, 0.3, 0.4}: mean 0.24, squared deviations sum 0.092, sd =
  // sqrt(0.092 / 4) = 0.151658, se = sd / sqrt(5) = 0.0678233, t = 0.24 / se = 3.5386, df = 4.
  const PairedTTest r = pairedTTest({0.6, 0.8, 0.5, 0.9, 0.7}, {0.4, 0.5, 0.5, 0.6, 0.3});
  ASSERT_TRUE(r.defined);
  EXPECT_EQ(r.n, 5);
  EXPECT_NEAR(r.meanDiff, 0.24, 1e-12);
  EXPECT_NEAR(r.sdDiff, 0.151658, 1e-6);
  EXPECT_NEAR(r.t, 3.5386, 1e-4);
  EXPECT_EQ(r.df, 4);
  // df = 4: P(|T| < t) = sin(th) (1 + cos^2(th) / 2), th = atan(t / 2) -> one-sided p = 0.01202.
  EXPECT_NEAR(r.pOneSided, 0.01202, 2e-5);
  EXPECT_NEAR(r.pTwoSided, 2 * r.pOneSided, 1e-12);
  // The other direction has p near 1.
  EXPECT_NEAR(pairedTTest({0.4, 0.5, 0.5, 0.6, 0.3}, {0.6, 0.8, 0.5, 0.9, 0.7}).pOneSided,
              1 - 0.01202, 2e-5);
}

TEST(StudentT, PairedTestDegenerateCases) {
  EXPECT_FALSE(pairedTTest({1}, {0}).defined);                 // one pair
  EXPECT_FALSE(pairedTTest({0.5, 0.5}, {0.5, 0.5}).defined);   // no difference at all
  const PairedTTest same = pairedTTest({1, 1, 1}, {0, 0, 0});  // constant positive difference
  EXPECT_TRUE(same.defined);
  EXPECT_TRUE(std::isinf(same.t) && same.t > 0);
  EXPECT_EQ(same.pOneSided, 0);
}

}  // namespace
}  // namespace kinvis
