// Quality against compression for a 128^3 x 64-frame particle-like sequence (Sec. V-B, Fig. 14:
// little degradation up to 4x, a visible drop at 8x). Slow, so disabled by default; run with
//   build/tests/kinvis_bake_tests --gtest_also_run_disabled_tests --gtest_filter='*Measure*'
// It prints encode and decode times, bytes per frame, RMSE, PSNR and slice SSIM per ratio.
#include <gtest/gtest.h>

#include <cstdio>
#include <ctime>

#include "bake/particle_frames.hpp"
#include "kinvis/bake/image_quality.hpp"
#include "kinvis/bake/temporal_codec.hpp"
#include "kinvis/core/timer.hpp"

namespace kinvis {
namespace {

TEST(TemporalCodecMeasure, DISABLED_Particles128Cubed64Frames) {
  const Vec3i dims(128, 128, 128);
  const int frameCount = 64;
  const size_t n = size_t(dims.prod());
  const auto frames = test::particleFrames(dims, frameCount, 6000);
  std::printf(
      "ratio  encode_s  encode_cpu_s  decode_ms/frame  bytes/frame  RMSE   PSNR_dB  SSIM(z "
      "slices)\n");
  double previous = -1;
  std::vector<uint8_t> decoded(n * frameCount);
  for (int ratio : {1, 2, 4, 8}) {
    Stopwatch encodeTime;
    const std::clock_t cpuStart = std::clock();  // all threads: wall time suffers on a busy machine
    const auto s = encodeVolumeSequence(frames.data(), dims, frameCount, {ratio, 8});
    const double encodeSeconds = encodeTime.seconds();
    const double encodeCpu = double(std::clock() - cpuStart) / CLOCKS_PER_SEC;
    Stopwatch decodeTime;
    for (int f = 0; f < frameCount; ++f) decodeFrame(s, f, decoded.data() + size_t(f) * n);
    const double decodeMs = 1000 * decodeTime.seconds() / frameCount;
    const double e = test::rmse(decoded.data(), frames.data(), decoded.size());
    // Structural measure: mean SSIM over the z slices 32, 64, 96 of every 8th frame.
    double s3 = 0;
    int slices = 0;
    for (int f = 0; f < frameCount; f += 8)
      for (int z : {32, 64, 96}) {
        const size_t at = size_t(f) * n + size_t(z) * dims.x() * dims.y();
        s3 += ssim(frames.data() + at, decoded.data() + at, dims.x(), dims.y(), 1), ++slices;
      }
    std::printf("%5d  %8.2f  %12.2f  %15.1f  %11.0f  %5.2f  %7.2f  %.4f\n", ratio, encodeSeconds,
                encodeCpu, decodeMs, s.bytesPerFrame(), e,
                psnr(decoded.data(), frames.data(), decoded.size()), s3 / slices);
    EXPECT_GT(e, previous) << "ratio " << ratio;
    previous = e;
  }
}

}  // namespace
}  // namespace kinvis
