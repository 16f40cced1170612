// The Appearance stage (no OpenGL): colour modes of Sec. IV-E, sizes of Sec. IV-F, and history
// keyed by particle id across slot reordering.
#include <gtest/gtest.h>

#include "kinvis/core/error.hpp"
#include "kinvis/look/appearance.hpp"
#include "render/render_test_util.hpp"

namespace kinvis {
namespace {

const ViewInfo kView{Vec3f(0, 0, 5), Vec3f(0, 0, 1), 0.01f};

float warmth(uint32_t rgba) {
  const Vec3f c = unpackRgba(rgba);
  return c.x() - c.z();
}

TEST(Appearance, DirectionColouringMakesApproachingParticlesWarmer) {
  ParticleSet p = test::particles(3);
  for (size_t i = 0; i < 3; ++i) p.setPosition(i, Vec3f(0, 1, 0));
  p.setDirection(0, Vec3f(0, 0, 1));   // toward the eye
  p.setDirection(1, Vec3f(1, 0, 0));   // across
  p.setDirection(2, Vec3f(0, 0, -1));  // away
  ParticleStyle style;
  style.colorModes = kColorDirection;
  style.color = Vec3f(0.8f, 0.8f, 0.8f);  // neutral, so temperature is read as red minus blue
  style.colorBlend = 1;
  Appearance a(style);
  std::vector<ParticleInstance> out;
  a.update(p, test::sphereFrames(p), kView, out);
  EXPECT_GT(warmth(out[0].rgba), warmth(out[1].rgba) + 0.2f);
  EXPECT_GT(warmth(out[1].rgba), warmth(out[2].rgba) + 0.2f);
  EXPECT_LT(warmth(out[2].rgba), 0.0f);  // receding is cool (blue above red)
}

TEST(Appearance, ColoursBlendWithThePreviousFrameByIdNotSlot) {
  ParticleSet p = test::particles(2);
  p.setPosition(0, Vec3f(0, 0, 1));
  p.setPosition(1, Vec3f(0, 0, 1));
  p.setDirection(0, Vec3f(0, 0, 1));   // id 0 approaches: warm
  p.setDirection(1, Vec3f(0, 0, -1));  // id 1 recedes: cool
  ParticleStyle style;
  style.colorModes = kColorDirection;
  style.colorBlend = 0.25f;
  Appearance a(style);
  std::vector<ParticleInstance> first, second;
  a.update(p, test::sphereFrames(p), kView, first);
  // Swap slots (as the simulation's reordering does) and reverse both directions.
  ParticleSet q = p;
  q.permute({1, 0});
  q.setDirection(0, Vec3f(0, 0, 1));   // id 1 now approaches
  q.setDirection(1, Vec3f(0, 0, -1));  // id 0 now recedes
  a.update(q, test::sphereFrames(q), kView, second);
  ASSERT_EQ(q.id[0], 1u);
  // Each particle moved only a quarter of the way toward its new colour.
  const float w0 = warmth(first[0].rgba), w1 = warmth(first[1].rgba);
  EXPECT_NEAR(warmth(second[1].rgba), w0 + 0.25f * (w1 - w0), 0.02f);  // id 0
  EXPECT_NEAR(warmth(second[0].rgba), w1 + 0.25f * (w0 - w1), 0.02f);  // id 1
}

TEST(Appearance, GoochLightingIsWarmWhereLitAndCoolInShadow) {
  ParticleSet p = test::particles(2);
  p.setPosition(0, Vec3f(0, 0, 1));                // normal toward the light
  p.setPosition(1, Vec3f(1, 0, 0.05f).normalized());  // normal across the light
  ParticleStyle style;
  style.colorModes = kColorLighting;
  style.colorBlend = 1;
  Appearance a(style);
  std::vector<ParticleInstance> out;
  a.update(p, test::sphereFrames(p), kView, out);
  EXPECT_GT(warmth(out[0].rgba), warmth(out[1].rgba) + 0.1f);
}

TEST(Appearance, ViewColouringDarkensParticlesTowardTheSilhouette) {
  // Both particles are lit the same (the light is perpendicular to both normals); only the angle
  // between the normal and the view vector differs.
  ParticleSet p = test::particles(2);
  p.setPosition(0, Vec3f(0, 0, 1));                   // facing the eye
  p.setPosition(1, Vec3f(1, 0, 0.1f).normalized());   // near the silhouette
  const ViewInfo sideLight{Vec3f(0, 0, 5), Vec3f(0, 1, 0), 0.01f};
  for (const uint32_t modes : {uint32_t(kColorConstant), uint32_t(kColorView)}) {
    ParticleStyle style;
    style.colorModes = modes;
    style.colorBlend = 1;
    Appearance a(style);
    std::vector<ParticleInstance> out;
    a.update(p, test::sphereFrames(p), sideLight, out);
    const float facing = unpackRgba(out[0].rgba).sum(), grazing = unpackRgba(out[1].rgba).sum();
    if (modes == kColorView) {
      EXPECT_GT(facing, 1.8f * grazing);
    } else {
      EXPECT_NEAR(facing, grazing, 0.02f);
    }
  }
}

TEST(Appearance, ParticlesStayBrightInShadow) {
  // Sec. IV-E: particles have their own light so they are not lost in dark regions.
  ParticleSet p = test::particles(1);
  p.setPosition(0, Vec3f(1, 0, 0));  // normal perpendicular to the light
  Appearance a;
  std::vector<ParticleInstance> out;
  a.update(p, test::sphereFrames(p), kView, out);
  EXPECT_GT(unpackRgba(out[0].rgba).maxCoeff(), 0.5f);
}

TEST(Appearance, CurvatureColourMapSeparatesFlatFromCurved) {
  ParticleSet p = test::particles(20);
  for (size_t i = 0; i < 20; ++i) p.setPosition(i, Vec3f(0, 0, 1));
  LocalFrames f = test::sphereFrames(p);
  for (size_t i = 0; i < 20; ++i) f.k1[i] = f.k2[i] = 0.1f * float(i);
  ParticleStyle style;
  style.colorModes = kColorCurvature;
  style.colorBlend = 1;
  Appearance a(style);
  std::vector<ParticleInstance> out;
  a.update(p, f, kView, out);
  EXPECT_GT(a.scalarMax(), 0.0f);
  EXPECT_GT((unpackRgba(out[0].rgba) - unpackRgba(out[19].rgba)).norm(), 0.5f);
}

TEST(Appearance, DensitySizeGrowsWhereParticlesAreSparse) {
  ParticleSet p = test::particles(2);
  p.setPosition(0, Vec3f(0, 0, 1));
  p.setPosition(1, Vec3f(0, 0, 1));
  const float density[2] = {1.0f, 9.0f};
  ParticleStyle style;
  style.shape = ParticleShape::Density;
  Appearance a(style);
  std::vector<ParticleInstance> out;
  a.update(p, test::sphereFrames(p), kView, out, density);
  EXPECT_GT(out[0].size, 2.0f * out[1].size);
}

TEST(Appearance, WorldShapesAreSizedAtTheTargetDistance) {
  ParticleSet p = test::particles(1);
  ParticleStyle style;
  style.shape = ParticleShape::Disc;
  style.sizePixels = 5;
  Appearance a(style);
  std::vector<ParticleInstance> out;
  a.update(p, test::sphereFrames(p), kView, out);
  EXPECT_FLOAT_EQ(out[0].size, 5 * kView.worldPerPixel);
}

TEST(ParticleStyle, ParsesAndRejects) {
  EXPECT_EQ(parseColorModes("direction+lighting", "--color"), kColorDirection | kColorLighting);
  EXPECT_EQ(parseParticleShape("stroke", "--shape"), ParticleShape::Stroke);
  EXPECT_TRUE(parseColor("#ff8000", "--c").isApprox(Vec3f(1, 128 / 255.f, 0)));
  EXPECT_THROW(parseColorModes("rainbow", "--color"), InputError);
  EXPECT_THROW(parseParticleShape("cube", "--shape"), InputError);
  EXPECT_THROW(parseColor("1,2", "--c"), InputError);
  EXPECT_THROW(parseColor("#12345z", "--c"), InputError);
}

TEST(ParticleStyle, ColourModeNamesReadBackToTheSameModes) {
  for (uint32_t modes = 0; modes < 32; ++modes)
    EXPECT_EQ(parseColorModes(colorModesName(modes), "--color"), modes) << colorModesName(modes);
  EXPECT_EQ(colorModesName(parseColorModes("view+gooch+direction", "--color")), "lighting+direction+view");
  EXPECT_EQ(colorModesName(kColorConstant), "constant");
}

}  // namespace
}  // namespace kinvis
