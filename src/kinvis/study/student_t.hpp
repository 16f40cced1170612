#pragma once
// Student's t distribution through the regularized incomplete beta function, and the paired
// t-test the paper used for Table I (Sec. VII: paired sample t-test, one-sided alternative).
#include <vector>

namespace kinvis {

/// I_x(a, b), the regularized incomplete beta function, for a, b > 0 and x in [0, 1]
/// (continued fraction evaluated with the modified Lentz method, relative error ~1e-14).
double regularizedIncompleteBeta(double a, double b, double x);

/// P(T <= t) for Student's t with df > 0 degrees of freedom (df need not be an integer).
double studentTCdf(double t, double df);

/// Result of a paired t-test of the mean of (a_i - b_i) against zero.
struct PairedTTest {
  int n = 0;            ///< pairs
  double meanDiff = 0;  ///< mean of a_i - b_i
  double sdDiff = 0;    ///< sample standard deviation of the differences (n - 1 in the denominator)
  double t = 0;         ///< meanDiff / (sdDiff / sqrt(n)); +-inf when sdDiff = 0 and meanDiff != 0
  double df = 0;        ///< n - 1
  double pOneSided = 0;  ///< P(T >= t): the alternative "a is larger"; NaN when undefined
  double pTwoSided = 0;  ///< P(|T| >= |t|)
  bool defined = false;  ///< false with fewer than 2 pairs or when every difference is 0
};

/// Paired t-test of a against b (same length).
PairedTTest pairedTTest(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace kinvis
