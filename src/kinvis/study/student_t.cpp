#include "kinvis/study/student_t.hpp"

#include <cmath>
#include <limits>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {

// Continued fraction of I_x(a, b) (Numerical Recipes' betacf, modified Lentz).
double betaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1) < kEps) break;
  }
  return h;
}

}  // namespace

double regularizedIncompleteBeta(double a, double b, double x) {
  KINVIS_CHECK(a > 0 && b > 0 && x >= 0 && x <= 1, "incomplete beta outside its domain");
  if (x == 0 || x == 1) return x;
  const double logFront =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(logFront);
  // The fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry otherwise.
  if (x < (a + 1) / (a + b + 2)) return front * betaContinuedFraction(a, b, x) / a;
  return 1 - front * betaContinuedFraction(b, a, 1 - x) / b;
}

double studentTCdf(double t, double df) {
  KINVIS_CHECK(df > 0, "t distribution needs df > 0");
  if (std::isnan(t)) return t;
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  // P(|T| > |t|) = I_{df / (df + t^2)}(df / 2, 1 / 2).
  const double tail = 0.5 * regularizedIncompleteBeta(0.5 * df, 0.5, df / (df + t * t));
  return t >= 0 ? 1 - tail : tail;
}

PairedTTest pairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  KINVIS_CHECK(a.size() == b.size(), "paired samples differ in length");
  PairedTTest r;
  r.n = int(a.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.t = r.pOneSided = r.pTwoSided = nan;
  if (r.n == 0) return r;
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += a[i] - b[i];
  r.meanDiff = sum / r.n;
  if (r.n < 2) return r;
  double ss = 0;
  for (size_t i = 0; i < a.size(); ++i)
    ss += (a[i] - b[i] - r.meanDiff) * (a[i] - b[i] - r.meanDiff);
  r.sdDiff = std::sqrt(ss / (r.n - 1));
  r.df = r.n - 1;
  if (r.sdDiff == 0 && r.meanDiff == 0) return r;
  r.defined = true;
  r.t = r.sdDiff == 0 ? std::copysign(std::numeric_limits<double>::infinity(), r.meanDiff)
                      : r.meanDiff / (r.sdDiff / std::sqrt(double(r.n)));
  r.pOneSided = 1 - studentTCdf(r.t, r.df);
  if (r.t > 0)
    r.pOneSided = 0.5 * regularizedIncompleteBeta(0.5 * r.df, 0.5, r.df / (r.df + r.t * r.t));
  if (std::isinf(r.t)) r.pOneSided = r.t > 0 ? 0.0 : 1.0;
  r.pTwoSided =
      std::isinf(r.t) ? 0.0 : regularizedIncompleteBeta(0.5 * r.df, 0.5, r.df / (r.df + r.t * r.t));
  return r;
}

}  // namespace kinvis
