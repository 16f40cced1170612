// Volume pass on llvmpipe: a sphere field ray-cast where the camera says it is; particles in front
// of an opaque volume occlude it, particles behind it are hidden, particles inside semi-transparent
// volume show through it, tinted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/render/view_budget.hpp"
#include "kinvis/render/volume_pass.hpp"
#include "kinvis/volume/volume_fields.hpp"
#include "render/render_test_util.hpp"

namespace kinvis {
namespace {

constexpr int kW = 160, kH = 120;

class VolumeRenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    volume_ = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=40&R=0.6"));
    context_ = std::make_unique<EglContext>();
    target_ = std::make_unique<Framebuffer>(kW, kH);
    scene_ = std::make_unique<SceneRenderer>(nullptr);
    camera_.azimuthDeg = 0;
    camera_.elevationDeg = 0;
    camera_.fitToBox(volume_.bounds(), float(kW) / kH);
    view_ = camera_.view(kW, kH);
  }
  /// Inside the sphere (|x| < 0.6) red with the given opacity per voxel, outside transparent.
  TransferFunction sphereTf(float alpha) {
    return TransferFunction({{0.0, {0.9f, 0.15f, 0.1f, alpha}}, {0.58, {0.9f, 0.15f, 0.1f, alpha}},
                             {0.62, {0, 0, 0, 0}}, {3.0, {0, 0, 0, 0}}});
  }
  Image render(const std::vector<ParticleInstance>& instances, VolumePass* pass) {
    target_->bind();
    scene_->draw(view_, SceneSettings{}, instances, volume_.bounds().diagonal());
    if (pass) pass->draw(view_, VolumeStyle{});
    Image image;
    target_->read(image);
    return image;
  }
  Vec3f pixelOf(const Image& image, const Vec3f& world) {
    const Vec2f px = test::project(view_, world);
    return image.at(int(px.x()), int(px.y()));
  }
  ParticleInstance particle(const Vec3f& p) {
    return ParticleInstance{p.x(), p.y(), p.z(), 10.f, 0, 0, 1, packRgba(Vec3f(0.1f, 0.95f, 0.2f))};
  }

  ScalarVolume volume_;
  std::unique_ptr<EglContext> context_;
  std::unique_ptr<Framebuffer> target_;
  std::unique_ptr<SceneRenderer> scene_;
  Camera camera_;
  CameraView view_;
};

TEST_F(VolumeRenderTest, SphereFieldAppearsWhereTheCameraSaysItIs) {
  VolumePass pass(volume_, sphereTf(1.0f));
  const Image image = render({}, &pass);
  const Vec3f bg = SceneSettings{}.background;
  const Vec3f right = view_.viewFromWorld.block<1, 3>(0, 0).transpose();  // image x, world
  const Vec3f up = view_.viewFromWorld.block<1, 3>(1, 0).transpose();
  for (const Vec3f& dir : {right, Vec3f(-right), up, Vec3f(-up)}) {
    const Vec3f inside = pixelOf(image, 0.5f * dir), outside = pixelOf(image, 0.8f * dir);
    EXPECT_GT(inside.x(), 0.2f);
    EXPECT_GT(inside.x(), 2 * inside.y());  // red
    EXPECT_NEAR(outside.x(), bg.x(), 0.02f);
    EXPECT_NEAR(outside.z(), bg.z(), 0.02f);
  }
  // Shaded: the centre faces the eye and is brighter than near the rim.
  EXPECT_GT(pixelOf(image, Vec3f::Zero()).x(), pixelOf(image, 0.56f * right).x());
}

TEST_F(VolumeRenderTest, ParticlesInFrontOccludeParticlesBehindAreHidden) {
  VolumePass pass(volume_, sphereTf(1.0f));
  const Vec3f toEye = (view_.eye - Vec3f::Zero()).normalized();
  const Vec3f right = view_.viewFromWorld.block<1, 3>(0, 0).transpose();
  const Vec3f front = 0.8f * toEye + 0.25f * right, back = -0.8f * toEye - 0.25f * right;
  const Image image = render({particle(front), particle(back)}, &pass);
  const Vec3f cf = pixelOf(image, front), cb = pixelOf(image, back);
  EXPECT_GT(cf.y(), 0.6f);  // green particle over the sphere
  EXPECT_LT(cf.x(), 0.3f);
  EXPECT_GT(cb.x(), 2 * cb.y());  // the sphere hides the particle behind it
  // Without the volume the particle behind is visible there, so the test can fail.
  const Image bare = render({particle(back)}, nullptr);
  EXPECT_GT(pixelOf(bare, back).y(), 0.6f);
}

TEST_F(VolumeRenderTest, ParticleInsideSemiTransparentVolumeShowsTinted) {
  VolumePass pass(volume_, sphereTf(0.04f));
  const Image with = render({particle(Vec3f::Zero())}, &pass);
  const Image without = render({}, &pass);
  const Vec3f c = pixelOf(with, Vec3f::Zero()), v = pixelOf(without, Vec3f::Zero());
  EXPECT_GT(c.y(), v.y() + 0.2f);  // the particle shows through
  EXPECT_GT(c.x(), 0.15f);         // tinted by the tissue in front of it
  EXPECT_LT(c.y(), 0.9f);
}

}  // namespace
}  // namespace kinvis

namespace kinvis {
namespace {

TEST_F(VolumeRenderTest, RaysClippedToTheOccupiedBricksLeaveThePictureUnchanged) {
  // Only a small sphere (|x| < 0.3) has opacity: rays start and end in the few bricks around it.
  auto tf = [](bool corners) {
    std::vector<TransferFunction::Point> points = {
        {0.0, {0.2f, 0.5f, 0.9f, 0.25f}}, {0.28, {0.2f, 0.5f, 0.9f, 0.25f}}, {0.32, {0, 0, 0, 0}}};
    // The same plus the box's far corners (|x| > 1.6): every brick row is occupied again.
    if (corners) points.insert(points.end(), {{1.58, {0, 0, 0, 0}}, {1.62, {1, 1, 1, 1}}, {3.0, {1, 1, 1, 1}}});
    else points.push_back({3.0, {0, 0, 0, 0}});
    return TransferFunction(points);
  };
  VolumePass tight(volume_, tf(false)), whole(volume_, tf(true));
  const Image a = render({}, &tight), b = render({}, &whole);
  const Vec2f centre = test::project(view_, Vec3f::Zero());
  const float radius = (test::project(view_, Vec3f(0.45f, 0, 0)) - centre).norm();
  int compared = 0, differing = 0, blue = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if ((Vec2f(float(x), float(y)) - centre).norm() > radius) continue;  // clear of the corners
      ++compared;
      if ((a.at(x, y) - b.at(x, y)).cwiseAbs().maxCoeff() > 1.5f / 255) ++differing;
      if (a.at(x, y).z() > a.at(x, y).x() + 0.1f) ++blue;
    }
  EXPECT_GT(compared, 400);
  EXPECT_GT(blue, compared / 4);  // the small sphere shows
  EXPECT_EQ(differing, 0);
  // And work was saved: with the tight TF only the rays through the box of occupied bricks (about
  // the middle 3/5 of each axis) are marched, and they take far fewer samples. Without clipping
  // every ray through the volume's box would be marched, as many as with the corners occupied.
  tight.setCountWork(true);
  whole.setCountWork(true);
  EXPECT_EQ(test::differingPixels(render({}, &tight), a, 0.0f), 0);  // counting changes nothing
  const VolumePass::Work tightWork = tight.lastWork();
  render({}, &whole);
  const VolumePass::Work wholeWork = whole.lastWork();
  std::printf("rays %llu of %llu, samples %llu of %llu\n", (unsigned long long)tightWork.rays,
              (unsigned long long)wholeWork.rays, (unsigned long long)tightWork.samples,
              (unsigned long long)wholeWork.samples);
  EXPECT_GT(tightWork.rays, uint64_t(compared / 2));
  EXPECT_LT(double(tightWork.rays), 0.6 * double(wholeWork.rays));
  EXPECT_LT(double(tightWork.samples), 0.6 * double(wholeWork.samples));
}

// Issue 19: textures over their budget hold every 2nd sample along each axis. A 1024^3 scan then
// takes 512^3 textures under the default budget (a 512^3 one its own); drawn so, a semi-transparent
// sphere is where it was and looks as it did: same opacity per world distance (the TF's opacities
// stay per voxel of the volume), PSNR >= 30 dB against the full-resolution textures.
TEST_F(VolumeRenderTest, TexturesOverTheirBudgetTakeEverySecondSample) {
  EXPECT_EQ(VolumePass::textureStride(Vec3i(1024, 1024, 1024)), 2);
  EXPECT_EQ(VolumePass::textureStride(Vec3i(512, 512, 512)), 1);
  EXPECT_EQ(VolumePass::textureStride(Vec3i(2048, 2048, 2048)), 4);
  const size_t full = size_t(volume_.voxelCount()) * VolumePass::kTextureBytesPerSample;
  VolumePass fine(volume_, sphereTf(0.08f)), coarse(volume_, sphereTf(0.08f), nullptr, full / 2);
  EXPECT_EQ(fine.textureStride(), 1);
  EXPECT_EQ(coarse.textureStride(), 2);
  const Image a = render({}, &fine), b = render({}, &coarse);
  double se = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) se += (double(a.rgb[i]) - b.rgb[i]) * (double(a.rgb[i]) - b.rgb[i]);
  const double mse = se / double(a.rgb.size());
  const double psnr = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99.0;
  EXPECT_GE(psnr, 30.0);
  EXPECT_GT(pixelOf(b, Vec3f::Zero()).x(), pixelOf(b, Vec3f(0.8f, 0, 0)).x() + 0.1f) << "the sphere still shows";
}

TEST_F(VolumeRenderTest, TexturesFilledSlabBySlabAreTheWholeTextures) {
  // Three slices per slab: slabs that end inside bricks, brick boundaries (every 8th slice) in the
  // middle of slabs and on their edges, and a last slab of one slice (40 = 13 x 3 + 1).
  const size_t threeSlices = 3 * size_t(volume_.dims.x()) * volume_.dims.y() * VolumePass::kTextureBytesPerSample;
  const VolumeFields fields(volume_, FieldOptions{});
  for (const VolumeFields* f : {static_cast<const VolumeFields*>(nullptr), &fields}) {
    VolumePass whole(volume_, sphereTf(0.08f), f);
    VolumePass slabs(volume_, sphereTf(0.08f), f, VolumePass::kDefaultTextureBudget, threeSlices);
    for (VolumePass* p : {&whole, &slabs}) p->setCountWork(true);
    const Image a = render({}, &whole), b = render({}, &slabs);
    EXPECT_EQ(a.rgb, b.rgb) << (f ? "fields" : "samples");
    // The same bricks were found empty: the rays skipped the same space.
    EXPECT_EQ(whole.lastWork().rays, slabs.lastWork().rays);
    EXPECT_EQ(whole.lastWork().samples, slabs.lastWork().samples);
    EXPECT_GT(slabs.lastWork().samples, 0u);
  }
}

}  // namespace
}  // namespace kinvis

namespace kinvis {
namespace {

// A view budget reads the depth of a frame; drawDepth gives it without ray casting the volume.
TEST_F(VolumeRenderTest, DepthAloneIsTheDepthOfTheFrameWithoutTheVolumesColour) {
  const Vec3f toEye = (view_.eye - Vec3f::Zero()).normalized();
  const Vec3f right = view_.viewFromWorld.block<1, 3>(0, 0).transpose();
  const Vec3f front = 0.8f * toEye + 0.25f * right;
  const std::vector<ParticleInstance> instances = {particle(front), particle(-0.3f * right)};
  SceneContent content;
  content.volume = &volume_;
  content.tf = sphereTf(1.0f);
  SceneRenderer scene(content);
  const float diagonal = volume_.bounds().diagonal();
  target_->bind();
  scene.draw(view_, SceneSettings{}, instances, diagonal);
  const auto frameDepth = readDepth(kW, kH);
  Image frame, colour;
  target_->read(frame);
  scene.drawDepth(view_, SceneSettings{}, instances, diagonal);
  const auto depthAlone = readDepth(kW, kH);
  target_->read(colour);
  // The particles wrote depth (so the comparison can fail), and renderDepth wrote the same.
  size_t drawn = 0;
  for (size_t n = 0; n < frameDepth->depth.size(); ++n) {
    drawn += frameDepth->depth[n] < 1.0f;
    ASSERT_EQ(frameDepth->depth[n], depthAlone->depth[n]) << "pixel " << n;
  }
  EXPECT_GT(drawn, 20u);
  // The frame shows the red sphere; the depth pass left the background there.
  const Vec3f bg = SceneSettings{}.background;
  const Vec2f inside = test::project(view_, Vec3f(0.5f * -right));
  EXPECT_GT(frame.at(int(inside.x()), int(inside.y())).x(), 0.2f);
  EXPECT_NEAR(colour.at(int(inside.x()), int(inside.y())).x(), bg.x(), 0.02f);
}

}  // namespace
}  // namespace kinvis
