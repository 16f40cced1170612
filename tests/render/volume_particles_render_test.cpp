// The particle layer of the volume pass (Sec. V-B, Fig. 13) on llvmpipe: particles splatted on two
// level sets of sphere-field (f = |x|) — a full sphere f = 0.25 and, on f = 0.7, only the band that
// projects outside radius 0.5 — so the inner level shows in the central disc, the outer level in
// an outer ring, and nothing in the annulus between. The particle TF chosen at playback selects
// which level shows; switching it only calls the setter.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "kinvis/bake/volume_splat.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/render/volume_pass.hpp"
#include "render/render_test_util.hpp"

namespace kinvis {
namespace {

constexpr int kSize = 160;
constexpr float kInner = 0.25f, kOuter = 0.7f;
constexpr float kRadius = 1.5f;  // splat radius, particle-grid voxels

/// Share of pixels in each region that show the particle colour, and their mean colour.
struct RegionStats {
  float particleShare = 0;
  Vec3f mean = Vec3f::Zero();
};

class VolumeParticlesRenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    volume_ = makeBuiltinVolume(parseBuiltinSpec("builtin:sphere-field?n=40"));
    context_ = std::make_unique<EglContext>();
    target_ = std::make_unique<Framebuffer>(kSize, kSize);
    scene_ = std::make_unique<SceneRenderer>(nullptr);
    camera_.azimuthDeg = 30;
    camera_.elevationDeg = 20;
    camera_.fitToBox(volume_.bounds(), 1.0f);
    view_ = camera_.view(kSize, kSize);
    toEye_ = view_.eye.normalized();
    right_ = view_.viewFromWorld.block<1, 3>(0, 0).transpose();
    grid_ = particleGridFor(volume_, 64);
    frame_.resize(grid_.voxelCount());
    splatParticles(twoLevels(), grid_, kRadius, frame_.data());
    glCreateTextures(GL_TEXTURE_3D, 1, &texture_);
    glTextureStorage3D(texture_, 1, GL_R8, grid_.dims.x(), grid_.dims.y(), grid_.dims.z());
    upload(frame_);
    for (GLenum p : {GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER}) glTextureParameteri(texture_, p, GL_LINEAR);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      glTextureParameteri(texture_, w, GL_CLAMP_TO_EDGE);
  }
  void TearDown() override { glDeleteTextures(1, &texture_); }

  void upload(const std::vector<uint8_t>& bytes) {
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage3D(texture_, 0, 0, 0, 0, grid_.dims.x(), grid_.dims.y(), grid_.dims.z(), GL_RED,
                        GL_UNSIGNED_BYTE, bytes.data());
  }
  /// Fibonacci points on the inner sphere, and on the outer one where they project beyond 0.5.
  ParticleSet twoLevels() const {
    std::vector<Vec3f> points;
    const auto sphere = [&](float radius, int n, float minAxisDistance) {
      for (int i = 0; i < n; ++i) {
        const float z = 1 - 2 * (i + 0.5f) / float(n), rho = std::sqrt(1 - z * z), phi = 2.39996323f * float(i);
        const Vec3f p = radius * Vec3f(rho * std::cos(phi), rho * std::sin(phi), z);
        if ((p - p.dot(toEye_) * toEye_).norm() >= minAxisDistance) points.push_back(p);
      }
    };
    sphere(kInner, 3000, 0.0f);
    sphere(kOuter, 12000, 0.5f);
    ParticleSet ps;
    ps.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) ps.setPosition(i, points[i]), ps.iso[i] = points[i].norm();
    return ps;
  }
  /// PTF of weight 1 on [a, b], ramping to 0 over 0.03 on both sides.
  static ParticleTransferFunction band(double a, double b) {
    return ParticleTransferFunction({a - 0.03, a, b, b + 0.03}, {0, 1, 1, 0});
  }
  static TransferFunction clearTf() { return TransferFunction({{0.0, {0, 0, 0, 0}}, {3.0, {0, 0, 0, 0}}}); }
  /// Blue (far from the particle orange) inside |x| < r with opacity alpha per voxel, clear outside.
  static TransferFunction solidTf(double r, float alpha) {
    return TransferFunction({{0.0, {0.15f, 0.35f, 0.9f, alpha}}, {r - 0.02, {0.15f, 0.35f, 0.9f, alpha}},
                             {r + 0.02, {0, 0, 0, 0}}, {3.0, {0, 0, 0, 0}}});
  }
  Image render(VolumePass& pass, const VolumeStyle& style = {}) {
    target_->bind();
    scene_->draw(view_, SceneSettings{}, {}, volume_.bounds().diagonal());
    pass.draw(view_, style);
    Image image;
    target_->read(image);
    return image;
  }
  /// Pixels whose distance from the volume centre's image lies in [lo, hi) world units (measured
  /// in the plane through the centre facing the camera).
  RegionStats region(const Image& image, float lo, float hi) const {
    const Vec2f c = test::project(view_, Vec3f::Zero());
    const float pxPerUnit = (test::project(view_, right_) - c).norm();
    RegionStats s;
    int n = 0, particle = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const float d = (Vec2f(x + 0.5f, y + 0.5f) - c).norm() / pxPerUnit;
        if (d < lo || d >= hi) continue;
        const Vec3f p = image.at(x, y);
        ++n;
        s.mean += p;
        particle += p.x() > 0.3f && p.x() > 2 * p.z() && p.y() > 0.3f * p.x() && p.y() < 0.8f * p.x() ? 1 : 0;
      }
    EXPECT_GT(n, 100);
    s.mean /= float(std::max(n, 1));
    s.particleShare = float(particle) / float(std::max(n, 1));
    return s;
  }
  static float maxDifference(const Image& a, const Image& b) {
    float m = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) m = std::max(m, (a.at(x, y) - b.at(x, y)).cwiseAbs().maxCoeff());
    return m;
  }

  ScalarVolume volume_;
  std::unique_ptr<EglContext> context_;
  std::unique_ptr<Framebuffer> target_;
  std::unique_ptr<SceneRenderer> scene_;
  Camera camera_;
  CameraView view_;
  Vec3f toEye_, right_;
  ParticleVolumeGrid grid_;
  std::vector<uint8_t> frame_;
  GLuint texture_ = 0;
};

// Regions in world units from the centre: inside the inner sphere's image, the annulus between the
// two levels, and the outer band.
constexpr float kDisc = 0.18f, kGapLo = 0.36f, kGapHi = 0.42f, kRingLo = 0.56f, kRingHi = 0.66f;

TEST_F(VolumeParticlesRenderTest, ParticleTfAtPlaybackHidesParticlesOutsideItsRange) {
  // The TF is clear, so every brick is empty for the DVR: particles show only because empty-space
  // skipping keeps the bricks the PTF admits.
  VolumePass pass(volume_, clearTf());
  pass.setParticleVolume(texture_, grid_, kRadius);
  pass.setParticleTransferFunction(band(0.2, 0.3));  // the inner level only
  const Image inner = render(pass);
  EXPECT_GT(region(inner, 0, kDisc).particleShare, 0.9f);
  EXPECT_LT(region(inner, kGapLo, kGapHi).particleShare, 0.01f);
  EXPECT_LT(region(inner, kRingLo, kRingHi).particleShare, 0.01f);
  const Vec3f disc = region(inner, 0, kDisc).mean;
  EXPECT_GT(disc.x(), 0.45f);  // orange: red over green over blue
  EXPECT_GT(disc.y(), 0.2f);
  EXPECT_LT(disc.z(), 0.2f);

  pass.setParticleTransferFunction(band(0.65, 0.75));  // the outer level only
  const Image outer = render(pass);
  EXPECT_LT(region(outer, 0, kDisc).particleShare, 0.01f);
  EXPECT_LT(region(outer, kGapLo, kGapHi).particleShare, 0.01f);
  EXPECT_GT(region(outer, kRingLo, kRingHi).particleShare, 0.8f);
  // Background in the hidden regions.
  const Vec3f bg = SceneSettings{}.background;
  EXPECT_LT((region(outer, 0, kDisc).mean - bg).cwiseAbs().maxCoeff(), 0.01f);
  EXPECT_LT((region(outer, kGapLo, kGapHi).mean - bg).cwiseAbs().maxCoeff(), 0.01f);
}

TEST_F(VolumeParticlesRenderTest, TissueInFrontHidesParticlesBehindIt) {
  // An opaque blue ball |x| < 0.4 around the inner level: its particles are behind tissue.
  VolumePass pass(volume_, solidTf(0.4, 1.0f));
  pass.setParticleVolume(texture_, grid_, kRadius);
  pass.setParticleTransferFunction(band(0.2, 0.75));  // both levels
  const Image image = render(pass);
  const RegionStats disc = region(image, 0, kDisc);
  EXPECT_LT(disc.particleShare, 0.01f);
  EXPECT_GT(disc.mean.z(), 2 * disc.mean.x());  // the ball's blue, not particle orange
  EXPECT_GT(region(image, kRingLo, kRingHi).particleShare, 0.8f);  // outer particles, nothing in front
  // Semi-transparent tissue lets them through, tinted.
  VolumePass thin(volume_, solidTf(0.4, 0.02f));
  thin.setParticleVolume(texture_, grid_, kRadius);
  thin.setParticleTransferFunction(band(0.2, 0.75));
  EXPECT_GT(region(render(thin), 0, kDisc).particleShare, 0.5f);
}

TEST_F(VolumeParticlesRenderTest, ZeroParticleTfGivesTheImageWithoutParticles) {
  const TransferFunction tf = solidTf(0.5, 0.05f);
  VolumePass plain(volume_, tf);
  const Image reference = render(plain);
  VolumePass withParticles(volume_, tf);
  withParticles.setParticleVolume(texture_, grid_, kRadius);
  withParticles.setParticleTransferFunction(ParticleTransferFunction());  // all zero
  EXPECT_LE(maxDifference(render(withParticles), reference), 1.0f / 255 + 1e-6f);
  // The same pass with particles admitted differs, so the comparison can fail.
  withParticles.setParticleTransferFunction(band(0.2, 0.3));
  EXPECT_GT(test::differingPixels(render(withParticles), reference, 0.05f), 200);
  // Taking the particle volume away restores the plain image.
  withParticles.setParticleVolume(0, grid_, kRadius);
  EXPECT_LE(maxDifference(render(withParticles), reference), 1.0f / 255 + 1e-6f);
}

TEST_F(VolumeParticlesRenderTest, SwitchingTheParticleTfNeedsOnlyTheSetter) {
  VolumePass pass(volume_, solidTf(0.5, 0.03f));
  pass.setParticleVolume(texture_, grid_, kRadius);
  pass.setParticleTransferFunction(band(0.2, 0.3));
  const Image first = render(pass);
  pass.setParticleTransferFunction(band(0.65, 0.75));
  const Image second = render(pass);
  EXPECT_GT(test::differingPixels(first, second, 0.05f), 500);
  pass.setParticleTransferFunction(band(0.2, 0.3));
  EXPECT_LE(maxDifference(render(pass), first), 1.0f / 255 + 1e-6f);
  // The pass never wrote to the caller's particle texture.
  std::vector<uint8_t> readBack(frame_.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(texture_, 0, GL_RED, GL_UNSIGNED_BYTE, GLsizei(readBack.size()), readBack.data());
  EXPECT_EQ(readBack, frame_);
  // The caller rewrites the texture (the next frame of a bake): the pass shows it with no call.
  upload(std::vector<uint8_t>(frame_.size(), 0));
  const Image cleared = render(pass);
  EXPECT_GT(region(first, 0, kDisc).particleShare, 0.5f);
  EXPECT_LT(region(cleared, 0, kDisc).particleShare, 0.01f);
  // What is left is the DVR alone (up to where rays sample: bricks the PTF admits are marched).
  VolumePass plain(volume_, solidTf(0.5, 0.03f));
  EXPECT_LT(test::differingPixels(cleared, render(plain), 0.03f), kSize * kSize / 100);
}

}  // namespace
}  // namespace kinvis
