#include "kinvis/bake/image_quality.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {

constexpr int kWindow = 11;
constexpr double kSigma = 1.5;

std::vector<double> luma(const uint8_t* p, int width, int height, int channels) {
  std::vector<double> y(size_t(width) * height);
  for (size_t i = 0; i < y.size(); ++i) {
    const uint8_t* px = p + i * size_t(channels);
    y[i] = channels >= 3 ? 0.299 * px[0] + 0.587 * px[1] + 0.114 * px[2] : double(px[0]);
  }
  return y;
}

/// Gaussian-weighted mean of every valid 11x11 window, separably: (width-10) x (height-10) values.
std::vector<double> windowMean(const std::vector<double>& image, int width, int height,
                               const double* weights) {
  const int ow = width - kWindow + 1, oh = height - kWindow + 1;
  std::vector<double> rows(size_t(ow) * height), out(size_t(ow) * oh);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int i = 0; i < kWindow; ++i) s += weights[i] * image[size_t(y) * width + x + i];
      rows[size_t(y) * ow + x] = s;
    }
  for (int y = 0; y < oh; ++y)
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int i = 0; i < kWindow; ++i) s += weights[i] * rows[size_t(y + i) * ow + x];
      out[size_t(y) * ow + x] = s;
    }
  return out;
}

}  // namespace

double psnr(const uint8_t* a, const uint8_t* b, size_t count) {
  KINVIS_CHECK(count > 0, "psnr of no samples");
  double sum = 0;
  for (size_t i = 0; i < count; ++i) {
    const double d = double(a[i]) - double(b[i]);
    sum += d * d;
  }
  if (sum == 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / (sum / double(count)));
}

double ssim(const uint8_t* a, const uint8_t* b, int width, int height, int channels) {
  KINVIS_CHECK(width >= kWindow && height >= kWindow, "ssim needs images of at least 11x11");
  KINVIS_CHECK(channels >= 1 && channels <= 4, "ssim takes 1 to 4 channels");
  double weights[kWindow], total = 0;
  for (int i = 0; i < kWindow; ++i) {
    const double d = i - kWindow / 2;
    total += weights[i] = std::exp(-d * d / (2 * kSigma * kSigma));
  }
  for (double& w : weights) w /= total;
  const std::vector<double> x = luma(a, width, height, channels),
                            y = luma(b, width, height, channels);
  std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
  for (size_t i = 0; i < x.size(); ++i)
    xx[i] = x[i] * x[i], yy[i] = y[i] * y[i], xy[i] = x[i] * y[i];
  const std::vector<double> mx = windowMean(x, width, height, weights),
                            my = windowMean(y, width, height, weights),
                            mxx = windowMean(xx, width, height, weights),
                            myy = windowMean(yy, width, height, weights),
                            mxy = windowMean(xy, width, height, weights);
  const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  double sum = 0;
  for (size_t i = 0; i < mx.size(); ++i) {
    const double vx = mxx[i] - mx[i] * mx[i], vy = myy[i] - my[i] * my[i];
    const double cov = mxy[i] - mx[i] * my[i];
    sum += (2 * mx[i] * my[i] + c1) * (2 * cov + c2) /
           ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
  }
  return sum / double(mx.size());
}

}  // namespace kinvis
