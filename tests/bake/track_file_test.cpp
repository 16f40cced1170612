// tracks.bin: a loop survives the round trip, and damaged files are one clear error.
#include <gtest/gtest.h>

#include <cmath>

#include "kinvis/bake/track_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/rng.hpp"

namespace kinvis {
namespace {

LoopedSequence randomLoop(int frames, int perFrame) {
  Rng rng(7);
  LoopedSequence loop;
  loop.frames = frames;
  loop.stepsPerFrame = 2;
  loop.frameStart.push_back(0);
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < perFrame; ++i) {
      Vec3f n(rng.uniform() - 0.5f, rng.uniform() - 0.5f, rng.uniform() - 0.5f);
      Vec3f d = n.cross(Vec3f(0.3f, -0.2f, 0.9f));
      n.normalize(), d.normalize();
      loop.samples.push_back({rng.uniform(), rng.uniform() * 5, -rng.uniform(), d.x(), d.y(), d.z(),
                              n.x(), n.y(), n.z(), 3, 0.2f, 0.3f, rng.uniform(), uint32_t(f * 1000 + i),
                              float(i % 7)});
    }
    loop.frameStart.push_back(uint32_t(loop.samples.size()));
  }
  loop.particleCount = size_t(perFrame * frames);
  return loop;
}

TEST(TrackFile, RoundTripKeepsEverythingButTheFace) {
  const LoopedSequence loop = randomLoop(5, 300);
  const std::string bytes = encodeTracks(loop);
  EXPECT_EQ(bytes.size(), 12 + 4 + 4 + 8 + 8 + 6 * 8 + 8 + loop.samples.size() * kTrackSampleBytes);
  const LoopedSequence back = decodeTracks(bytes, "tracks.bin");
  ASSERT_EQ(back.frames, 5);
  EXPECT_EQ(back.stepsPerFrame, 2);
  EXPECT_EQ(back.particleCount, loop.particleCount);
  EXPECT_EQ(back.frameStart, loop.frameStart);
  ASSERT_EQ(back.samples.size(), loop.samples.size());
  double worstNormal = 0, worstDirection = 0;
  for (size_t i = 0; i < loop.samples.size(); ++i) {
    const LoopSample &a = loop.samples[i], &b = back.samples[i];
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.iso, b.iso);
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.age, b.age);
    EXPECT_EQ(b.face, -1);
    worstNormal = std::max(worstNormal, double((Vec3f(a.nx, a.ny, a.nz) - Vec3f(b.nx, b.ny, b.nz)).norm()));
    worstDirection = std::max(worstDirection, double((Vec3f(a.dx, a.dy, a.dz) - Vec3f(b.dx, b.dy, b.dz)).norm()));
  }
  EXPECT_LT(worstNormal, 2e-4);
  EXPECT_LT(worstDirection, 2e-4);
}

TEST(TrackFile, OctahedralCoversTheWholeSphere) {
  for (const Vec3f& v : {Vec3f(0, 0, 1), Vec3f(0, 0, -1), Vec3f(1, 0, 0), Vec3f(-1, 0, 0),
                        Vec3f(0, -1, 0), Vec3f(0.6f, -0.48f, -0.64f)}) {
    int16_t code[2];
    encodeOctahedral(v.x(), v.y(), v.z(), code);
    EXPECT_LT((decodeOctahedral(code) - v.normalized()).norm(), 2e-4) << v.transpose();
  }
}

TEST(TrackFile, DamagedFilesAreOneInputError) {
  const std::string good = encodeTracks(randomLoop(3, 50));
  auto message = [](const std::string& bytes) {
    try {
      decodeTracks(bytes, "bake/tracks.bin");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(good.substr(0, good.size() - 10)).find("truncated"), std::string::npos);
  EXPECT_NE(message("not a tracks file at all").find("not a kinvis bake file"), std::string::npos);
  std::string newer = good;
  newer[8] = 9;  // version 9
  EXPECT_NE(message(newer).find("format version 9"), std::string::npos);
  std::string offsets = good;
  offsets[12 + 16 + 8 + 8] = 0x7f;  // frameStart[1] far beyond the samples
  EXPECT_NE(message(offsets).find("bake/tracks.bin:byte"), std::string::npos);
  EXPECT_NE(message(good + "x").find("trailing"), std::string::npos);
}

}  // namespace
}  // namespace kinvis
