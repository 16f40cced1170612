// Temporal codec of volume particle textures (Sec. V-B): exact at 1x, error growing with the
// ratio, sizes shrinking by the ratio, any frame count, deterministic, and its file format.
#include "kinvis/bake/temporal_codec.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "bake/particle_frames.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/core/rng.hpp"

namespace kinvis {
namespace {

std::vector<uint8_t> randomFrames(size_t count, uint64_t seed) {
  std::vector<uint8_t> v(count);
  Rng rng(seed);
  for (uint8_t& x : v) x = uint8_t(rng.next() >> 56);
  return v;
}

/// Decodes every frame and returns the RMSE against the original, intensity units.
double sequenceRmse(const EncodedVolumeSequence& s, const std::vector<uint8_t>& frames) {
  const size_t n = s.voxelCount();
  std::vector<uint8_t> decoded(n * size_t(s.frameCount()));
  for (int f = 0; f < s.frameCount(); ++f) decodeFrame(s, f, decoded.data() + size_t(f) * n);
  return test::rmse(decoded.data(), frames.data(), decoded.size());
}

TEST(TemporalCodec, RatioOneRoundTripIsByteExactForRandomAndParticleData) {
  const Vec3i dims(13, 7, 5);
  for (const auto& frames :
       {randomFrames(size_t(dims.prod()) * 10, 3), test::particleFrames(dims, 10, 6)}) {
    const EncodedVolumeSequence s = encodeVolumeSequence(frames.data(), dims, 10, {1, 8});
    std::vector<uint8_t> out(size_t(dims.prod()));
    for (int f = 0; f < 10; ++f) {
      decodeFrame(s, f, out.data());
      EXPECT_TRUE(std::equal(out.begin(), out.end(), frames.begin() + f * dims.prod()))
          << "frame " << f;
    }
  }
}

TEST(TemporalCodec, ErrorGrowsMonotonicallyWithCompression) {
  const Vec3i dims(32, 32, 32);
  for (int frameCount : {64, 10}) {
    const auto frames = test::particleFrames(dims, frameCount, 120);
    double previous = -1;
    for (int ratio : {1, 2, 4, 8}) {
      const auto s = encodeVolumeSequence(frames.data(), dims, frameCount, {ratio, 8});
      const double e = sequenceRmse(s, frames);
      if (ratio == 1) {
        EXPECT_EQ(e, 0.0);
      }
      EXPECT_GT(e, previous) << frameCount << " frames, ratio " << ratio;
      // Lossy, but still the same particles: far below the blobs' own RMS intensity.
      EXPECT_LT(e, 0.5 * test::rmse(frames.data(), std::vector<uint8_t>(frames.size()).data(),
                                    frames.size()))
          << frameCount << " frames, ratio " << ratio;
      previous = e;
    }
  }
}

TEST(TemporalCodec, ByteSizeShrinksByAboutTheRatio) {
  const Vec3i dims(32, 32, 32);
  const auto frames = test::particleFrames(dims, 64, 120);
  const auto raw = encodeVolumeSequence(frames.data(), dims, 64, {1, 8});
  EXPECT_NEAR(raw.bytesPerFrame(), double(dims.prod()), 1.0);
  for (int ratio : {2, 4, 8}) {
    const auto s = encodeVolumeSequence(frames.data(), dims, 64, {ratio, 8});
    EXPECT_NEAR(double(raw.byteSize()) / double(s.byteSize()), ratio, 0.03 * ratio)
        << "ratio " << ratio;
    EXPECT_DOUBLE_EQ(s.bytesPerFrame(), double(s.byteSize()) / 64);
  }
}

TEST(TemporalCodec, BitsPerBlockMeetTheBudgetAndShortLastBlockWorks) {
  const Vec3i dims(16, 12, 10);
  const auto frames = test::particleFrames(dims, 10, 20);
  for (int ratio : {2, 4, 8}) {
    const auto s = encodeVolumeSequence(frames.data(), dims, 10, {ratio, 8});
    ASSERT_EQ(s.blocks().size(), 2u);
    EXPECT_EQ(s.blocks()[1].frameCount, 2);
    for (const TemporalBlock& block : s.blocks()) {
      int bits = 0;
      for (const CoefficientPlane& p : block.planes) bits += p.bits;
      EXPECT_EQ(bits, 8 * block.frameCount / ratio) << "ratio " << ratio;
      EXPECT_EQ(block.wordOffset * 4 % kBlockAlignBytes, 0u);
    }
    EXPECT_LT(sequenceRmse(s, frames), 30.0) << "ratio " << ratio;
  }
}

TEST(TemporalCodec, ConstantVolumesDecodeExactlyAtEveryRatio) {
  const Vec3i dims(9, 8, 7);
  std::vector<uint8_t> frames(size_t(dims.prod()) * 12, 77);
  std::fill(frames.begin(), frames.begin() + dims.prod() * 3, 0);  // a blank start
  for (int ratio : {2, 4, 8})
    EXPECT_EQ(sequenceRmse(encodeVolumeSequence(frames.data(), dims, 12, {ratio, 4}), frames), 0.0)
        << "ratio " << ratio;
}

TEST(TemporalCodec, OutputDoesNotDependOnTheThreadCount) {
  const Vec3i dims(40, 40, 40);
  const auto frames = test::particleFrames(dims, 16, 60);
  const int before = threadCount();
  setThreadCount(1);
  const auto one = encodeVolumeSequence(frames.data(), dims, 16, {4, 8});
  setThreadCount(2);
  const auto two = encodeVolumeSequence(frames.data(), dims, 16, {4, 8});
  setThreadCount(before);
  EXPECT_EQ(one.words(), two.words());
  std::ostringstream a, b;
  writeEncodedSequence(one, a), writeEncodedSequence(two, b);
  EXPECT_EQ(a.str(), b.str());
}

TEST(TemporalCodec, BadOptionsAreInputErrors) {
  const std::vector<uint8_t> frames(8, 0);
  EXPECT_THROW(encodeVolumeSequence(frames.data(), Vec3i(2, 2, 2), 1, {3, 8}), InputError);
  EXPECT_THROW(encodeVolumeSequence(frames.data(), Vec3i(2, 2, 2), 1, {2, 0}), InputError);
  EXPECT_THROW(encodeVolumeSequence(frames.data(), Vec3i(2, 2, 2), 1, {2, kMaxBlockFrames + 1}),
               InputError);
}

TEST(TemporalCodecFile, WriteThenReadGivesTheSameSequence) {
  const Vec3i dims(11, 9, 6);
  const auto frames = test::particleFrames(dims, 13, 10);
  for (int ratio : {1, 2, 4, 8}) {
    const auto s = encodeVolumeSequence(frames.data(), dims, 13, {ratio, 4});
    std::stringstream file;
    writeEncodedSequence(s, file);
    EXPECT_EQ(file.str().size(), s.byteSize()) << "ratio " << ratio;
    const auto back = readEncodedSequence(file, "seq.kvtc");
    EXPECT_EQ(back.dims(), dims);
    EXPECT_EQ(back.frameCount(), 13);
    EXPECT_EQ(back.ratio(), ratio);
    EXPECT_EQ(back.words(), s.words());
    std::vector<uint8_t> x(size_t(dims.prod())), y(x.size());
    for (int f = 0; f < 13; ++f) {
      decodeFrame(s, f, x.data()), decodeFrame(back, f, y.data());
      EXPECT_EQ(x, y) << "ratio " << ratio << " frame " << f;
    }
  }
}

/// The message of the InputError that reading `bytes` throws, or "" when none is thrown.
std::string readError(const std::string& bytes) {
  std::istringstream in(bytes);
  try {
    readEncodedSequence(in, "seq.kvtc");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "seq.kvtc");
    return e.what();
  }
  return "";
}

void put32(std::string& bytes, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[at + size_t(i)] = char(v >> (8 * i));
}

TEST(TemporalCodecFile, DamagedFilesAreInputErrorsThatSayWhatWasExpected) {
  const Vec3i dims(8, 8, 8);
  const auto frames = test::particleFrames(dims, 10, 5);
  std::ostringstream out;
  writeEncodedSequence(encodeVolumeSequence(frames.data(), dims, 10, {4, 8}), out);
  const std::string good = out.str();
  ASSERT_EQ(readError(good), "");

  std::string bad = good;
  bad[0] = 'X';
  EXPECT_NE(readError(bad).find("magic"), std::string::npos);
  bad = good;
  put32(bad, 4, 2);
  EXPECT_NE(readError(bad).find("newer"), std::string::npos);
  for (size_t cut : {size_t(2), size_t(20), size_t(60), good.size() - 1})
    EXPECT_NE(readError(good.substr(0, cut)).find("truncated"), std::string::npos) << cut;
  bad = good;
  put32(bad, 24, 3);  // ratio
  EXPECT_NE(readError(bad).find("inconsistent"), std::string::npos);
  bad = good;
  put32(bad, 32, 5);  // block count
  EXPECT_NE(readError(bad).find("inconsistent"), std::string::npos);
  bad = good;
  put32(bad, 44 + 8, 16);  // first coefficient of block 0: 16 bits breaks the budget
  EXPECT_NE(readError(bad).find("inconsistent"), std::string::npos);
  bad = good;
  put32(bad, 36, 12345);  // word count
  EXPECT_NE(readError(bad).find("inconsistent"), std::string::npos);
}

}  // namespace
}  // namespace kinvis
