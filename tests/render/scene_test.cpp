// Headless rendering on llvmpipe: images are checked by properties (where particles show, what
// they cover, what stays stable), never by golden pixels.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "kinvis/render/scene_renderer.hpp"
#include "render/render_test_util.hpp"

namespace kinvis {
namespace {

constexpr int kW = 160, kH = 120;

class SceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = test::icosphere(3);
    renderer_ = std::make_unique<OffscreenRenderer>(kW, kH, &mesh_);
    camera_.azimuthDeg = 0;
    camera_.elevationDeg = 0;
    camera_.fitToBox(mesh_.bounds(), float(kW) / kH);
    view_ = camera_.view(kW, kH);  // looks from +z at the origin
  }
  Image render(const std::vector<ParticleInstance>& instances,
               ParticleShape shape = ParticleShape::Point, const CameraView* view = nullptr) {
    SceneSettings s;
    s.shape = shape;
    Image image;
    renderer_->render(view ? *view : view_, s, instances, mesh_.bounds().diagonal(), image);
    return image;
  }
  // Instances from hand-placed particles through the Appearance stage.
  std::vector<ParticleInstance> look(const ParticleSet& p, ParticleStyle style,
                                     Appearance* appearance = nullptr) {
    Appearance local(style);
    Appearance& a = appearance ? *appearance : local;
    a.setStyle(style);
    std::vector<ParticleInstance> out;
    a.update(p, test::sphereFrames(p), ViewInfo{view_.eye, view_.lightDirWorld, view_.worldPerPixel},
             out);
    return out;
  }

  TriMesh mesh_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  Camera camera_;
  CameraView view_;
};

TEST_F(SceneTest, SurfaceIsShadedOverTheBackground) {
  const Image image = render({});
  const Vec3f corner = image.at(2, 2);
  const Vec3f centre = image.at(kW / 2, kH / 2);
  EXPECT_NEAR(corner.x(), SceneSettings{}.background.x(), 0.01f);
  EXPECT_GT(centre.mean(), corner.mean() + 0.3f);  // the sphere is lit in the middle
  // Lit from the upper left: that side is brighter than the lower right.
  EXPECT_GT(image.at(kW / 2 - 20, kH / 2 - 20).mean(), image.at(kW / 2 + 20, kH / 2 + 20).mean());
}

TEST_F(SceneTest, ParticleOnTheSurfaceShowsInItsColour) {
  ParticleSet p = test::particles(1);
  p.setPosition(0, Vec3f(0.2f, 0.1f, 1.0f).normalized());
  ParticleStyle style;
  style.color = Vec3f(1.0f, 0.1f, 0.1f);
  style.sizePixels = 8;
  const Image with = render(look(p, style));
  const Vec2f px = test::project(view_, p.position(0));
  const Vec3f c = with.at(int(px.x()), int(px.y()));
  EXPECT_GT(c.x(), 0.5f);
  EXPECT_LT(c.y(), 0.25f);
  EXPECT_LT(c.z(), 0.25f);
  // A round point of 8 px covers about pi * 4^2 = 50 pixels.
  const int covered = test::differingPixels(with, render({}));
  EXPECT_GT(covered, 30);
  EXPECT_LT(covered, 80);
}

TEST_F(SceneTest, ParticleBehindTheShapeIsHidden) {
  ParticleSet p = test::particles(1);
  p.setPosition(0, Vec3f(0.2f, 0.1f, -1.0f).normalized());  // far side of the sphere
  ParticleStyle style;
  style.sizePixels = 10;
  EXPECT_EQ(test::differingPixels(render(look(p, style)), render({})), 0);
  // The same particle is visible from the other side, so the test can fail.
  Camera back = camera_;
  back.azimuthDeg = 180;
  const CameraView view = back.view(kW, kH);
  EXPECT_GT(test::differingPixels(render(look(p, style), ParticleShape::Point, &view),
                                  render({}, ParticleShape::Point, &view)),
            40);
}

TEST_F(SceneTest, StrokeCoversMorePixelsAlongTheMotionThanAPoint) {
  ParticleStyle style;
  style.sizePixels = 4;
  style.strokeFrames = 6;
  style.strokeWidth = 1;  // the full size: this test is about the length
  const Image empty = render({});
  // A particle moving in +x over the front of the sphere, several frames.
  Appearance appearance(style);
  ParticleSet p = test::particles(1);
  std::vector<ParticleInstance> pointInst, strokeInst;
  style.shape = ParticleShape::Stroke;
  for (int f = 0; f <= 12; ++f) {
    p.setPosition(0, Vec3f(-0.4f + 0.06f * f, 0.0f, 1.0f).normalized());
    p.setDirection(0, Vec3f(1, 0, 0));
    strokeInst = look(p, style, &appearance);
  }
  style.shape = ParticleShape::Point;
  pointInst = look(p, style);
  const Image point = render(pointInst, ParticleShape::Point);
  const Image stroke = render(strokeInst, ParticleShape::Stroke);
  const int pointPixels = test::differingPixels(point, empty);
  const int strokePixels = test::differingPixels(stroke, empty);
  EXPECT_GT(strokePixels, 2 * pointPixels);
  const Vec2f extent = test::differenceExtent(stroke, empty);
  EXPECT_GT(extent.x(), 2.5f * extent.y());  // long along x, the direction of motion
}

TEST_F(SceneTest, DefaultStrokesAreLongAndThin) {
  // Interrante found stroke length critical (Sec. IV-F): a default stroke is several particle
  // sizes long and a fraction of one wide, not a blob about one size long (issue 15: it was
  // 6 frames of motion at the full size).
  ParticleStyle style;
  style.sizePixels = 4;
  style.shape = ParticleShape::Stroke;
  const Image empty = render({});
  Appearance appearance(style);
  ParticleSet p = test::particles(1);
  // 1.5 pixels per frame across the front of the sphere: the default speed (0.002 x the box
  // diagonal per step) in the default view, where the sphere fills about half the picture.
  const float step = 1.5f * view_.worldPerPixel;
  std::vector<ParticleInstance> inst;
  for (int f = 0; f <= 40; ++f) {
    p.setPosition(0, Vec3f(-0.3f + step * f, 0.0f, 1.0f));
    p.setDirection(0, Vec3f(1, 0, 0));
    inst = look(p, style, &appearance);
  }
  const Vec2f extent = test::differenceExtent(render(inst, ParticleShape::Stroke), empty);
  EXPECT_GT(extent.x(), 4.0f * style.sizePixels);  // 21 px; with 6 frames at the full size: 14
  EXPECT_GT(extent.x(), 6.0f * extent.y());        // 21 x 1 px; before: 14 x 3
}

TEST_F(SceneTest, ConsecutiveFramesDifferOnlyWhereParticlesAre) {
  ParticleSet p = test::particles(30);
  for (size_t i = 0; i < p.size(); ++i) {
    const float a = 0.2f * float(i);
    p.setPosition(i, Vec3f(0.6f * std::cos(a), 0.6f * std::sin(a), 0.8f).normalized());
  }
  ParticleStyle style;
  style.sizePixels = 5;
  const Image a = render(look(p, style));
  std::vector<Vec2f> where;
  for (size_t i = 0; i < p.size(); ++i) where.push_back(test::project(view_, p.position(i)));
  for (size_t i = 0; i < p.size(); ++i) {
    p.setPosition(i, (p.position(i) + Vec3f(0.1f, 0.05f, 0)).normalized());
    where.push_back(test::project(view_, p.position(i)));
  }
  const Image b = render(look(p, style));
  int changed = 0, farFromParticles = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      if ((a.at(x, y) - b.at(x, y)).cwiseAbs().maxCoeff() <= 0.01f) continue;
      ++changed;
      float nearest = 1e9f;
      for (const Vec2f& w : where) nearest = std::min(nearest, (w - Vec2f(x + 0.5f, y + 0.5f)).norm());
      if (nearest > 5.0f) ++farFromParticles;
    }
  EXPECT_GT(changed, 100);
  EXPECT_EQ(farFromParticles, 0);
}

TEST_F(SceneTest, PerspectiveSizeMakesNearParticlesLarger) {
  // One particle just beyond the near plane, one beside and behind the sphere.
  ParticleSet near = test::particles(1), far = test::particles(1);
  near.setPosition(0, Vec3f(0.3f, 0.0f, camera_.distance - 1.05f * camera_.nearPlane));
  far.setPosition(0, Vec3f(-1.6f, 0.0f, -1.0f));
  ParticleStyle style;
  style.sizePixels = 6;
  const Image empty = render({});
  auto pixels = [&](const ParticleSet& p, ParticleShape shape) {
    style.shape = shape;
    return test::differingPixels(render(look(p, style), shape), empty);
  };
  EXPECT_GT(pixels(near, ParticleShape::Perspective), 2 * pixels(far, ParticleShape::Perspective));
  // Constant screen size: the same coverage at both distances.
  EXPECT_NEAR(pixels(near, ParticleShape::Point), pixels(far, ParticleShape::Point), 8);
}

TEST_F(SceneTest, DiscLiesInTheTangentPlane) {
  // Near the silhouette the tangent plane is seen edge-on: the disc is much wider than tall
  // for a particle on the sphere's left rim (normal almost along -x, camera on +z).
  ParticleSet p = test::particles(1);
  p.setPosition(0, Vec3f(-0.9f, 0.0f, 0.4359f));
  ParticleStyle style;
  style.shape = ParticleShape::Disc;
  style.sizePixels = 14;
  const Image empty = render({});
  const Vec2f extent = test::differenceExtent(render(look(p, style), ParticleShape::Disc), empty);
  EXPECT_GT(extent.y(), 1.4f * extent.x());  // foreshortened across, full along the rim
  EXPECT_GT(extent.y(), 8.0f);
}

}  // namespace
}  // namespace kinvis

namespace kinvis {
namespace {

// runBeside: OpenGL work on a second thread with the renderer's context, CPU work here; the
// context is current here again afterwards, and the exceptions of either come back.
TEST_F(SceneTest, WorkBesideRunsOnASecondThreadWithTheContextAndGivesItBack) {
  const Image before = render({});
  std::thread::id glThread, cpuThread;
  std::string rendererThere;
  renderer_->runBeside(
      [&](SceneRenderer&) {
        glThread = std::this_thread::get_id();
        const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        rendererThere = name ? name : "";
      },
      [&] { cpuThread = std::this_thread::get_id(); });
  EXPECT_NE(glThread, std::this_thread::get_id());
  EXPECT_EQ(cpuThread, std::this_thread::get_id());
  EXPECT_EQ(rendererThere, renderer_->rendererName()) << "the context was current on the second thread";
  EXPECT_EQ(render({}).rgb, before.rgb);
  // The second thread's exception first, then this thread's; the context comes back either way.
  EXPECT_THROW(renderer_->runBeside([](SceneRenderer&) { throw std::runtime_error("gl"); },
                                    [] { throw std::logic_error("cpu"); }),
               std::runtime_error);
  EXPECT_THROW(renderer_->runBeside([](SceneRenderer&) {}, [] { throw std::logic_error("cpu"); }),
               std::logic_error);
  EXPECT_EQ(render({}).rgb, before.rgb);
}

}  // namespace
}  // namespace kinvis
