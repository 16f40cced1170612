// GPU playback of compressed volume particle textures (Sec. V-B) on llvmpipe: the compute-shader
// decoder gives the CPU reference decoder's frames, to within one level per voxel, at every ratio.
#include "kinvis/play/temporal_decode.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "bake/particle_frames.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/render/egl_context.hpp"

namespace kinvis {
namespace {

class TemporalDecodeTest : public ::testing::Test {
 protected:
  void SetUp() override { context_ = std::make_unique<EglContext>(); }

  /// The R8 texture read back, x fastest.
  std::vector<uint8_t> readBack(const TemporalVolumeDecoder& decoder, Vec3i dims) {
    std::vector<uint8_t> texels(size_t(dims.prod()));
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTextureImage(decoder.texture(), 0, GL_RED, GL_UNSIGNED_BYTE, GLsizei(texels.size()),
                      texels.data());
    EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
    return texels;
  }

  std::unique_ptr<EglContext> context_;
};

TEST_F(TemporalDecodeTest, GpuFramesMatchTheCpuDecoderAtEveryRatio) {
  const Vec3i dims(21, 18, 13);  // not multiples of the work group, odd voxel count
  const int frameCount = 10;     // a full block of 8 and a short one of 2
  const auto frames = test::particleFrames(dims, frameCount, 25);
  for (int ratio : {1, 2, 4, 8}) {
    const auto sequence = encodeVolumeSequence(frames.data(), dims, frameCount, {ratio, 8});
    TemporalVolumeDecoder decoder(sequence);
    EXPECT_EQ(decoder.gpuBytes(), 4 * sequence.words().size());
    std::vector<uint8_t> cpu(size_t(dims.prod()));
    for (int frame : {0, 3, 7, 8, 9, 5}) {
      decoder.decode(frame);
      EXPECT_EQ(decoder.frame(), frame);
      const auto gpu = readBack(decoder, dims);
      decodeFrame(sequence, frame, cpu.data());
      int worst = 0;
      size_t nonzero = 0;
      for (size_t v = 0; v < cpu.size(); ++v) {
        worst = std::max(worst, std::abs(int(gpu[v]) - int(cpu[v])));
        nonzero += gpu[v] > 0;
      }
      EXPECT_LE(worst, ratio == 1 ? 0 : 1) << "ratio " << ratio << " frame " << frame;
      EXPECT_GT(nonzero, 0u) << "ratio " << ratio << " frame " << frame;  // particles are there
    }
  }
}

TEST_F(TemporalDecodeTest, ConstantSequenceWithNoPlanesDecodesToTheConstant) {
  const Vec3i dims(6, 5, 4);
  const std::vector<uint8_t> frames(size_t(dims.prod()) * 3, 42);
  const auto sequence = encodeVolumeSequence(frames.data(), dims, 3, {8, 8});
  TemporalVolumeDecoder decoder(sequence);
  decoder.decode(2);
  for (uint8_t v : readBack(decoder, dims)) ASSERT_EQ(v, 42);
}

}  // namespace
}  // namespace kinvis

namespace kinvis {
namespace {

// GPU decode time per 128^3 frame; slow on llvmpipe, so disabled by default. Run with
//   build/tests/kinvis_render_tests --gtest_also_run_disabled_tests --gtest_filter='*DecodeTime*'
TEST_F(TemporalDecodeTest, DISABLED_DecodeTime128Cubed) {
  const Vec3i dims(128, 128, 128);
  const auto frames = test::particleFrames(dims, 16, 1500);
  std::printf("ratio  gpu_bytes/frame  decode_ms/frame\n");
  for (int ratio : {1, 2, 4, 8}) {
    const auto sequence = encodeVolumeSequence(frames.data(), dims, 16, {ratio, 8});
    TemporalVolumeDecoder decoder(sequence);
    decoder.decode(0);
    glFinish();
    Stopwatch time;
    for (int f = 0; f < 16; ++f) decoder.decode(f);
    glFinish();
    const double ms = 1000 * time.seconds() / 16;
    std::printf("%5d  %15.0f  %15.1f\n", ratio, double(decoder.gpuBytes()) / 16, ms);
    // The last frame decoded at full size still matches the CPU decoder.
    std::vector<uint8_t> gpu = readBack(decoder, dims), cpu(gpu.size());
    decodeFrame(sequence, 15, cpu.data());
    int worst = 0;
    for (size_t v = 0; v < cpu.size(); ++v) worst = std::max(worst, std::abs(gpu[v] - cpu[v]));
    EXPECT_LE(worst, 1) << "ratio " << ratio;
  }
}

}  // namespace
}  // namespace kinvis
