// Sinks (PNG, MP4 through ffmpeg) and the orbit camera.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "kinvis/core/error.hpp"
#include "kinvis/render/camera.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "render/render_test_util.hpp"

namespace kinvis {
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const char* base = std::getenv("KINVIS_TEST_TMP");
  fs::path dir = fs::path(base ? base : fs::temp_directory_path().string()) /
               ("render_" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  pclose(pipe);
  return out;
}

Image gradient(int w, int h, int frame) {
  Image image;
  image.width = w;
  image.height = h;
  image.rgb.resize(size_t(w) * h * 3);
  for (size_t k = 0; k < image.rgb.size(); ++k) image.rgb[k] = uint8_t((k + frame * 7) % 251);
  return image;
}

TEST(FrameSink, Mp4HasTheRequestedFrameCountAndSize) {
  const fs::path out = tempDir("mp4") / "clip.mp4";
  SinkOptions options;
  options.width = 64;
  options.height = 48;
  options.frames = 7;
  auto sink = makeFrameSink(out.string(), options);
  for (int f = 0; f < 7; ++f) sink->write(gradient(64, 48, f));
  EXPECT_FALSE(fs::exists(out));  // only the temporary exists until finish
  sink->finish();
  ASSERT_TRUE(fs::exists(out));
  const std::string probe =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=width,height,nb_read_frames,pix_fmt,codec_name -of csv=p=0 '" + out.string() + "'");
  EXPECT_EQ(probe, "h264,64,48,yuv420p,7\n");
}

TEST(FrameSink, UnfinishedOutputLeavesNoFile) {
  const fs::path dir = tempDir("abort");
  SinkOptions options;
  options.width = 32;
  options.height = 32;
  options.frames = 3;
  {
    auto sink = makeFrameSink((dir / "clip.gif").string(), options);
    sink->write(gradient(32, 32, 0));
  }  // destroyed without finish, as on an error or Ctrl-C
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(FrameSink, PngPatternWritesOneFilePerFrame) {
  const fs::path dir = tempDir("pattern");
  SinkOptions options;
  options.width = 16;
  options.height = 8;
  options.frames = 3;
  auto sink = makeFrameSink((dir / "f%03d.png").string(), options);
  for (int f = 0; f < 3; ++f) sink->write(gradient(16, 8, f));
  sink->finish();
  EXPECT_TRUE(fs::exists(dir / "f000.png"));
  EXPECT_TRUE(fs::exists(dir / "f002.png"));
  EXPECT_FALSE(fs::exists(dir / "f003.png"));
}

TEST(FrameSink, BadOutputsAreInputErrors) {
  const fs::path dir = tempDir("bad");
  SinkOptions options;
  EXPECT_THROW(makeFrameSink((dir / "clip.avi").string(), options), InputError);
  EXPECT_THROW(makeFrameSink((dir / "none" / "clip.mp4").string(), options), InputError);
  EXPECT_THROW(makeFrameSink((dir / "a%d%d.png").string(), options), InputError);
  options.frames = 5;
  EXPECT_THROW(makeFrameSink((dir / "one.png").string(), options), InputError);
  options.width = 63;
  EXPECT_THROW(makeFrameSink((dir / "odd.mp4").string(), options), InputError);
}

TEST(FrameSink, MissingFfmpegSaysWhatToInstall) {
  setenv("KINVIS_FFMPEG", "/nonexistent/ffmpeg", 1);
  SinkOptions options;
  try {
    makeFrameSink((tempDir("noffmpeg") / "clip.mp4").string(), options);
    ADD_FAILURE() << "no error without ffmpeg";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("install ffmpeg"), std::string::npos) << e.what();
  }
  unsetenv("KINVIS_FFMPEG");
}

TEST(Camera, FitKeepsTheWholeBoxInView) {
  Box3 box;
  box.extend(Vec3f(-2, -1, -0.5f));
  box.extend(Vec3f(3, 1, 0.5f));
  for (float az : {0.f, 45.f, 130.f}) {
    Camera camera;
    camera.azimuthDeg = az;
    camera.fitToBox(box, 2.0f);
    const CameraView view = camera.view(200, 100);
    for (int k = 0; k < 8; ++k) {
      const Vec3f corner((k & 1) ? box.hi.x() : box.lo.x(), (k & 2) ? box.hi.y() : box.lo.y(),
                         (k & 4) ? box.hi.z() : box.lo.z());
      const Vec2f px = test::project(view, corner);
      EXPECT_GE(px.x(), 0);
      EXPECT_LE(px.x(), 200);
      EXPECT_GE(px.y(), 0);
      EXPECT_LE(px.y(), 100);
    }
  }
}

TEST(Camera, OrbitTurnsAboutUpAtConstantDistance) {
  Camera camera;
  camera.elevationDeg = 0;
  camera.fitToBox(test::icosphere(0).bounds(), 1.0f);
  const Vec3f a = camera.eye();
  camera.azimuthDeg += 90;
  const Vec3f b = camera.eye();
  EXPECT_NEAR((a - camera.target).norm(), (b - camera.target).norm(), 1e-4f);
  EXPECT_NEAR(a.y(), b.y(), 1e-4f);  // up = y: the height is kept
  EXPECT_NEAR((a - camera.target).dot(b - camera.target), 0.0f, 1e-3f);
}

TEST(Camera, SpecSetsEyeOrAnglesAndRejectsTypos) {
  const Box3 box = test::icosphere(0).bounds();
  Camera camera;
  applyCameraSpec(camera, "eye=0,0,5,target=0,0,0", box, 1.0f);
  EXPECT_TRUE(camera.eye().isApprox(Vec3f(0, 0, 5), 1e-4f));
  Camera angled;
  applyCameraSpec(angled, "az=90,el=0,dist=2", box, 1.0f);
  Camera fitted;
  fitted.fitToBox(box, 1.0f);
  EXPECT_NEAR(angled.distance, 2 * fitted.distance, 1e-4f);
  EXPECT_NEAR(angled.eye().z(), 0.0f, 1e-4f);
  Camera bad;
  EXPECT_THROW(applyCameraSpec(bad, "azz=3", box, 1.0f), InputError);
  EXPECT_THROW(applyCameraSpec(bad, "eye=1,2", box, 1.0f), InputError);
  EXPECT_THROW(applyCameraSpec(bad, "dist=-1", box, 1.0f), InputError);
}

}  // namespace
}  // namespace kinvis
