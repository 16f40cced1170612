// PSNR and SSIM, the quality measures of compressed particle textures (Sec. V-B, Fig. 14).
#include "kinvis/bake/image_quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "kinvis/core/rng.hpp"

namespace kinvis {
namespace {

constexpr int kW = 64, kH = 48;

/// A smooth grey image with some edges: values in [20, 220].
std::vector<uint8_t> pattern() {
  std::vector<uint8_t> image(size_t(kW) * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      image[size_t(y) * kW + x] = uint8_t(120 + 60 * std::sin(0.2 * x) * std::cos(0.15 * y) +
                                          ((x / 8 + y / 8) % 2 ? 40 : -40));
  return image;
}

std::vector<uint8_t> withNoise(const std::vector<uint8_t>& image, double amplitude) {
  std::vector<uint8_t> out(image.size());
  Rng rng(11);
  for (size_t i = 0; i < image.size(); ++i)
    out[i] = uint8_t(
        std::clamp(std::lround(image[i] + amplitude * (2 * rng.uniformDouble() - 1)), 0l, 255l));
  return out;
}

TEST(ImageQuality, IdenticalImagesHaveSsimOneAndInfinitePsnr) {
  const auto a = pattern();
  EXPECT_TRUE(std::isinf(psnr(a.data(), a.data(), a.size())));
  EXPECT_GT(psnr(a.data(), a.data(), a.size()), 0);
  EXPECT_NEAR(ssim(a.data(), a.data(), kW, kH, 1), 1.0, 1e-12);
}

TEST(ImageQuality, ConstantOffsetGivesTheAnalyticPsnr) {
  const auto a = pattern();
  for (int d : {1, 5, 30}) {
    std::vector<uint8_t> b(a);
    for (uint8_t& v : b) v = uint8_t(v + d);  // the pattern stays below 256 - 30
    EXPECT_NEAR(psnr(a.data(), b.data(), a.size()), 20 * std::log10(255.0 / d), 1e-9) << d;
    // SSIM's luminance term alone: (2 mu (mu + d) + C1) / (mu^2 + (mu + d)^2 + C1) per window,
    // close to 1 for small offsets and below 1 for any.
    const double s = ssim(a.data(), b.data(), kW, kH, 1);
    EXPECT_LT(s, 1.0) << d;
    EXPECT_GT(s, 0.9) << d;
  }
}

TEST(ImageQuality, MoreNoiseLowersBothMeasures) {
  const auto a = pattern();
  double lastPsnr = std::numeric_limits<double>::infinity(), lastSsim = 1.0;
  for (double amplitude : {2.0, 5.0, 10.0, 20.0, 40.0, 80.0}) {
    const auto b = withNoise(a, amplitude);
    const double p = psnr(a.data(), b.data(), a.size()), s = ssim(a.data(), b.data(), kW, kH, 1);
    EXPECT_LT(p, lastPsnr - 1.0) << amplitude;
    EXPECT_LT(s, lastSsim) << amplitude;
    EXPECT_GT(1 - s, 1.5 * (1 - lastSsim)) << amplitude;  // the loss grows with the noise
    // Uniform noise of amplitude A has variance A^2 / 3 (before rounding; clamping above 20).
    if (amplitude <= 20) {
      EXPECT_NEAR(p, 10 * std::log10(255.0 * 255.0 * 3 / (amplitude * amplitude)), 1.0)
          << amplitude;
    }
    lastPsnr = p, lastSsim = s;
  }
  EXPECT_LT(lastSsim, 0.6);  // +-80 noise on a 200-level pattern: structure mostly gone
}

TEST(ImageQuality, RgbImagesAreComparedOnLuma) {
  const auto a = pattern(), b = withNoise(a, 15);
  std::vector<uint8_t> a4, b4;
  for (size_t i = 0; i < a.size(); ++i) {
    a4.insert(a4.end(), {a[i], a[i], a[i], 255});
    b4.insert(b4.end(), {b[i], b[i], b[i], 0});  // alpha is ignored
  }
  EXPECT_NEAR(ssim(a4.data(), b4.data(), kW, kH, 4), ssim(a.data(), b.data(), kW, kH, 1), 1e-9);
}

}  // namespace
}  // namespace kinvis
