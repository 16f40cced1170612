// A closed mesh seen from outside: back faces and the particles on the far side are left out,
// and the picture is the same as when everything is drawn.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "kinvis/core/rng.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "render/render_test_util.hpp"

namespace kinvis {
namespace {

constexpr int kW = 200, kH = 150;

TriMesh reversed(TriMesh m) {
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

// The sphere less a cap on its far side (the camera looks from +z): open, so nothing is culled,
// and the hole cannot be seen.
TriMesh withHiddenHole(TriMesh m) {
  std::erase_if(m.triangles, [&](const std::array<int32_t, 3>& t) {
    return m.positions[t[0]].z() + m.positions[t[1]].z() + m.positions[t[2]].z() < -2.7f;
  });
  return m;
}

class HiddenSide : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = std::make_unique<EglContext>();
    target_ = std::make_unique<Framebuffer>(kW, kH);
    sphere_ = test::icosphere(4);
    camera_.azimuthDeg = 0;
    camera_.elevationDeg = 0;
    camera_.fitToBox(sphere_.bounds(), float(kW) / kH);
    view_ = camera_.view(kW, kH);
    // Particles all over the sphere, drawn large so that any on the far side would show.
    particles_ = test::particles(3000);
    Rng rng(3);
    for (size_t i = 0; i < particles_.size(); ++i) {
      const Vec3f p(rng.uniform() - 0.5f, rng.uniform() - 0.5f, rng.uniform() - 0.5f);
      particles_.setPosition(i, p.norm() > 1e-3f ? Vec3f(p.normalized()) : Vec3f(0, 0, 1));
    }
  }
  Image draw(SceneRenderer& scene, const std::vector<ParticleInstance>& instances,
             ParticleShape shape, bool occlusionCulling = true) {
    SceneSettings s;
    s.shape = shape;
    s.occlusionCulling = occlusionCulling;
    target_->bind();
    scene.draw(view_, s, instances, sphere_.bounds().diagonal());
    Image image;
    target_->read(image);
    return image;
  }
  std::vector<ParticleInstance> look(float hiddenSide, ParticleShape shape,
                                     bool inwardNormals = false) {
    ParticleStyle style;
    style.shape = shape;
    style.sizePixels = 6;
    style.colorBlend = 1;
    Appearance appearance(style);
    LocalFrames frames = test::sphereFrames(particles_);
    if (inwardNormals)
      for (size_t i = 0; i < frames.nx.size(); ++i)
        frames.nx[i] = -frames.nx[i], frames.ny[i] = -frames.ny[i], frames.nz[i] = -frames.nz[i];
    ViewInfo info{view_.eye, view_.lightDirWorld, view_.worldPerPixel};
    info.hiddenSide = hiddenSide;
    std::vector<ParticleInstance> out;
    appearance.update(particles_, frames, info, out);
    return out;
  }

  std::unique_ptr<EglContext> context_;
  std::unique_ptr<Framebuffer> target_;
  TriMesh sphere_;
  Camera camera_;
  CameraView view_;
  ParticleSet particles_;
};

TEST_F(HiddenSide, ClosedMeshesFromOutsideAreCulledOpenOnesAndCutOnesNot) {
  SceneRenderer closed(&sphere_);
  const TriMesh inward = reversed(sphere_);
  SceneRenderer inwardScene(&inward);
  const TriMesh holed = withHiddenHole(sphere_);
  ASSERT_LT(holed.triangles.size(), sphere_.triangles.size());
  SceneRenderer open(&holed);
  EXPECT_EQ(closed.hiddenSideSign(view_), 1.0f);
  EXPECT_EQ(inwardScene.hiddenSideSign(view_), -1.0f);
  EXPECT_EQ(open.hiddenSideSign(view_), 0.0f);
  // The near plane inside the sphere cuts it open: its inside shows, so nothing is left out.
  Camera inside = camera_;
  inside.distance = 0.5f;
  inside.nearPlane = 0.01f;
  EXPECT_EQ(closed.hiddenSideSign(inside.view(kW, kH)), 0.0f);
  // So does a far plane in front of the sphere's back.
  Camera shallow = camera_;
  shallow.farPlane = shallow.distance;
  EXPECT_EQ(closed.hiddenSideSign(shallow.view(kW, kH)), 0.0f);
}

TEST_F(HiddenSide, CullingBackFacesLeavesThePictureAsItWas) {
  SceneRenderer closed(&sphere_);
  const TriMesh holed = withHiddenHole(sphere_);
  SceneRenderer open(&holed);
  const TriMesh inward = reversed(sphere_);
  SceneRenderer inwardScene(&inward);
  const Image culled = draw(closed, {}, ParticleShape::Point);
  const Image all = draw(open, {}, ParticleShape::Point);
  const Image flipped = draw(inwardScene, {}, ParticleShape::Point);
  EXPECT_EQ(test::differingPixels(culled, all, 0.005f), 0);
  EXPECT_EQ(test::differingPixels(culled, flipped, 0.005f), 0);  // wound inward: culled the same
  // The sphere is there: most of the middle differs from the background.
  EXPECT_GT(culled.at(kW / 2, kH / 2).mean(), 0.3f);
  // And work was saved: with back faces culled the rasteriser makes one fragment per pixel the
  // sphere covers (each pixel lies in exactly one front face); drawing every face makes about twice
  // as many, as the open mesh shows.
  int covered = 0;
  const Image background = draw(closed, {}, ParticleShape::Point);  // same picture, for the count
  const Vec3f bg = SceneSettings{}.background;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) covered += (background.at(x, y) - bg).cwiseAbs().maxCoeff() > 0.01f;
  ASSERT_GT(covered, kW * kH / 8);
  for (SceneRenderer* scene : {&closed, &open, &inwardScene}) scene->surfacePass()->setCountWork(true);
  EXPECT_EQ(test::differingPixels(draw(closed, {}, ParticleShape::Point), culled, 0.0f), 0);  // counting changes nothing
  const uint64_t closedFragments = closed.surfacePass()->lastFragments();
  draw(inwardScene, {}, ParticleShape::Point);
  const uint64_t inwardFragments = inwardScene.surfacePass()->lastFragments();
  draw(open, {}, ParticleShape::Point);
  const uint64_t openFragments = open.surfacePass()->lastFragments();
  EXPECT_NEAR(double(closedFragments), double(covered), 0.02 * covered);
  EXPECT_EQ(inwardFragments, closedFragments);
  EXPECT_GT(double(openFragments), 1.7 * double(closedFragments));
}

TEST_F(HiddenSide, ParticlesOnTheFarSideAreLeftOutWithoutChangingThePicture) {
  SceneRenderer closed(&sphere_);
  for (ParticleShape shape : {ParticleShape::Point, ParticleShape::Disc}) {
    const std::vector<ParticleInstance> all = look(0, shape);
    const std::vector<ParticleInstance> kept = look(closed.hiddenSideSign(view_), shape);
    ASSERT_EQ(all.size(), particles_.size());
    // Seen from +z in perspective, less than half the sphere faces the eye: the far half goes,
    // every particle clearly in view stays, and so do those just behind the silhouette, whose
    // sprites still show past the outline.
    const size_t inView = size_t(std::count_if(
        all.begin(), all.end(), [](const ParticleInstance& p) { return p.z > 0.3f; }));
    EXPECT_LT(kept.size(), 0.6 * double(all.size()));
    EXPECT_GE(kept.size(), inView);
    for (const ParticleInstance& p : kept) EXPECT_GT(p.z, -0.15f);
    const Image a = draw(closed, all, shape), b = draw(closed, kept, shape);
    EXPECT_GT(test::differingPixels(a, draw(closed, {}, shape)), 1000);  // particles show
    EXPECT_EQ(test::differingPixels(a, b, 0.005f), 0) << particleShapeName(shape);
  }
  // Normals pointing into the solid with the sign for inward winding: the same particles go.
  const TriMesh inward = reversed(sphere_);
  SceneRenderer inwardScene(&inward);
  EXPECT_EQ(look(inwardScene.hiddenSideSign(view_), ParticleShape::Point, true).size(),
            look(closed.hiddenSideSign(view_), ParticleShape::Point).size());
}

TEST_F(HiddenSide, ParticlesTheSurfaceHidesAreDroppedWithoutChangingThePicture) {
  // An open mesh: nothing is culled by facing, so the far half of the particles reaches the
  // particle pass, where the occlusion tiles drop those the near half of the sphere covers.
  const TriMesh holed = withHiddenHole(sphere_);
  SceneRenderer open(&holed);
  ASSERT_EQ(open.hiddenSideSign(view_), 0.0f);
  for (ParticleShape shape : {ParticleShape::Point, ParticleShape::Perspective, ParticleShape::Density,
                              ParticleShape::Disc, ParticleShape::Stroke}) {
    std::vector<ParticleInstance> all = look(0, shape);
    if (shape == ParticleShape::Stroke)  // tails a little way round the sphere
      for (ParticleInstance& p : all) {
        const Vec3f tail = (Vec3f(p.x, p.y, p.z) + Vec3f(0.05f, 0.03f, 0)).normalized();
        p.ax = tail.x(), p.ay = tail.y(), p.az = tail.z();
      }
    const Image culled = draw(open, all, shape, true), drawn = draw(open, all, shape, false);
    EXPECT_GT(test::differingPixels(drawn, draw(open, {}, shape)), 1000) << particleShapeName(shape);
    EXPECT_EQ(test::differingPixels(culled, drawn, 0.005f), 0) << particleShapeName(shape);
  }
}

TEST_F(HiddenSide, OcclusionTilesDropTheParticlesBehindTheSurface) {
  // The tiles are built from the surface, then the depth is cleared: only the tiles can keep the
  // particles behind the sphere from showing through it.
  const TriMesh holed = withHiddenHole(sphere_);
  SurfacePass surface(holed);
  ParticlePass particles;
  OcclusionTiles tiles;
  const std::vector<ParticleInstance> all = look(0, ParticleShape::Point);
  // The eye is on +z. Behind: well inside the outline, so that every tile under a sprite is
  // covered by the sphere (tiles at the outline hold the background's depth and keep theirs).
  std::vector<ParticleInstance> front, back;
  for (const ParticleInstance& p : all)
    if (p.z > 0.3f) front.push_back(p);
    else if (p.z < -0.7f) back.push_back(p);
  const float bias = 0.003f * sphere_.bounds().diagonal();
  auto frame = [&](const std::vector<ParticleInstance>& instances, bool useTiles) {
    target_->bind();
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    surface.draw(view_, SurfaceStyle{});
    if (useTiles) tiles.build(kW, kH);
    glClear(GL_DEPTH_BUFFER_BIT);
    particles.draw(view_, ParticleShape::Point, instances, bias, useTiles ? &tiles : nullptr);
    Image image;
    target_->read(image);
    return image;
  };
  const Image bare = frame({}, false);
  EXPECT_GT(test::differingPixels(frame(back, false), bare), 500);  // drawn without the tiles
  EXPECT_EQ(test::differingPixels(frame(back, true), bare), 0);      // gone with them
  EXPECT_EQ(test::differingPixels(frame(front, true), frame(front, false)), 0);  // in front: kept
}

}  // namespace
}  // namespace kinvis
