// Gooch colouring of particles (Sec. IV-E after Gooch et al.): with the renderer's own camera and
// key light, the particles on the visible side span warm to cool, not only warm.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "kinvis/core/rng.hpp"
#include "kinvis/look/appearance.hpp"
#include "kinvis/render/camera.hpp"
#include "render/render_test_util.hpp"

namespace kinvis {
namespace {

// Blue share b / (r + g + b) of each visible particle's colour under `style`, sorted.
std::vector<float> visibleBlueShares(const ParticleStyle& style) {
  Camera camera;  // the default orbit view (az 30, el 20, +Y up) of a unit sphere
  Box3 box;
  box.extend(Vec3f(-1, -1, -1));
  box.extend(Vec3f(1, 1, 1));
  camera.fitToBox(box, 4.0f / 3.0f);
  const CameraView view = camera.view(400, 300);
  ParticleSet p = test::particles(4000);
  Rng rng(7);
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3f q(rng.uniform() - 0.5f, rng.uniform() - 0.5f, rng.uniform() - 0.5f);
    p.setPosition(i, q.norm() > 1e-3f ? Vec3f(q.normalized()) : Vec3f(0, 0, 1));
  }
  Appearance a(style);
  std::vector<ParticleInstance> out;
  a.update(p, test::sphereFrames(p), ViewInfo{view.eye, view.lightDirWorld, view.worldPerPixel},
           out);
  std::vector<float> shares;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.position(i).dot((view.eye - p.position(i)).normalized()) < 0.2f) continue;  // hidden
    const Vec3f c = unpackRgba(out[i].rgba);
    shares.push_back(c.z() / std::max(1e-6f, c.sum()));
  }
  std::sort(shares.begin(), shares.end());
  return shares;
}

float quantile(const std::vector<float>& sorted, double q) {
  return sorted[std::min(sorted.size() - 1, size_t(q * double(sorted.size())))];
}

TEST(GoochParticles, SpanWarmToCoolAcrossTheVisibleSide) {
  ParticleStyle style;  // the default orange
  style.colorModes = kColorLighting;
  const std::vector<float> shares = visibleBlueShares(style);
  ASSERT_GT(shares.size(), 1000u);
  // Before: 0.03 to 0.20 (the light near the eye made every visible particle warm); now 0.04 to
  // 0.44.
  EXPECT_LT(quantile(shares, 0.05), 0.08);  // the lit side: yellow-orange
  EXPECT_GT(quantile(shares, 0.95), 0.35);  // the unlit side: blue
}

TEST(GoochParticles, ConstantColourIsUnchanged) {
  ParticleStyle style;
  style.colorModes = kColorConstant;
  const std::vector<float> shares = visibleBlueShares(style);
  ASSERT_FALSE(shares.empty());
  EXPECT_LT(quantile(shares, 0.95), 0.06);  // orange stays orange, whatever the light
}

}  // namespace
}  // namespace kinvis
