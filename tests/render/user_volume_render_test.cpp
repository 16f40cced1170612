// Volumes like users' scans (issue 14): an 8-bit MRI-like head in NIfTI, a float CT with a thin
// bone shell in NRRD, a label map with thick slices in raw, each read back from its file and drawn
// as `kinvis render FILE --iso V` draws it (the level-set TF, one reconstructed field for the ray
// caster and the particles). Measured for every particle shape: particles show over the volume
// rendering (contrast |A - B| / |C - B| at particle pixels, A = particles + volume, B = volume
// alone, C = particles alone), the default ray step is as good as one 4x finer (PSNR over the
// object), and the particles lie on the level set the picture shows.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <memory>

#include "kinvis/look/appearance.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/volume/level_set_tf.hpp"
#include "render/render_test_util.hpp"
#include "support/user_volumes.hpp"
#include "cli_run.hpp"

namespace kinvis {
namespace {

constexpr int kW = 200, kH = 160;
const Vec3f kParticleColor(0.1f, 0.95f, 0.2f);

/// One user volume loaded from its file, with particles on its level set and a renderer.
class UserScene {
 public:
  /// `asStored`: the ray caster shows the samples as stored with the grey preset and stops at the
  /// particles' depth (how kinvis drew volumes before the level-set TF and the shared field).
  /// `fullFields`: every brick of the fields is computed before the domain is made (what kinvis
  /// did before the fields were computed by brick on first read).
  explicit UserScene(test::UserVolume& u, bool asStored = false, bool fullFields = false)
      : user_(u), asStored_(asStored) {
    RawVolumeOptions raw;
    if (u.name == "label-map") {
      raw.dims = u.volume.dims;
      raw.spacing = Vec3d(1, 1, 2);
    }
    volume_ = std::make_shared<ScalarVolume>(loadVolume(u.path, raw));
    const auto [lo, hi] = volume_->valueRange();
    const ParticleTransferFunction ptf = ParticleTransferFunction::narrow({u.iso}, 1e-4 * (hi - lo));
    if (fullFields) {
      auto fields = std::make_shared<const VolumeFields>(volume_, FieldOptions{});
      std::vector<uint32_t> all(size_t(fields->brickDims().prod()));
      for (size_t b = 0; b < all.size(); ++b) all[b] = uint32_t(b);
      fields->prepare(all);
      domain_ = std::make_shared<VolumeDomain>(fields, ptf, volume_->bounds(), volume_->source);
    } else {
      domain_ = std::make_shared<VolumeDomain>(volume_, ptf, FieldOptions{});
    }
    SimulationOptions options;
    options.particles = 2500;
    options.seed = 5;
    sim_ = std::make_unique<Simulation>(domain_, options);
    const Box3 box = domain_->bounds();
    camera_.fitToBox(box, float(kW) / kH);
    view_ = camera_.view(kW, kH);
    content_.volume = volume_.get();
    content_.fields = asStored ? nullptr : &domain_->fields();
    content_.tf = asStored ? TransferFunction::preset("grey")
                           : levelSetTf(domain_->fields(), domain_->ptf(), volume_->valueRange(), borderMedian(*volume_));
    renderer_ = std::make_unique<OffscreenRenderer>(kW, kH, content_);
  }

  /// Steps the simulation and collects instances of `shape` (strokes collect their tails).
  std::vector<ParticleInstance> instances(ParticleShape shape) {
    ParticleStyle style;
    style.shape = shape;
    style.color = kParticleColor;
    style.sizePixels = shape == ParticleShape::Stroke ? 3.0f : 4.0f;
    Appearance appearance(style);
    std::vector<ParticleInstance> out;
    for (int s = 0; s < 14; ++s) {
      sim_->step();
      sim_->refreshFrames();
      appearance.update(sim_->particles(), sim_->frames(), {view_.eye, view_.lightDirWorld, view_.worldPerPixel}, out);
    }
    return out;
  }

  Image render(const std::vector<ParticleInstance>& instances, ParticleShape shape, float opacity, float step) {
    SceneSettings settings;
    settings.shape = shape;
    settings.volume.opacityScale = opacity;
    settings.volume.stepVoxels = step;
    if (asStored_) settings.volume.particleToleranceVoxels = 0;
    Image image;
    renderer_->render(view_, settings, instances, domain_->bounds().diagonal(), image);
    return image;
  }

  const VolumeDomain& domain() const { return *domain_; }
  const Simulation& simulation() const { return *sim_; }

 private:
  test::UserVolume& user_;
  bool asStored_ = false;
  std::shared_ptr<ScalarVolume> volume_;
  std::shared_ptr<VolumeDomain> domain_;
  std::unique_ptr<Simulation> sim_;
  Camera camera_;
  CameraView view_;
  SceneContent content_;
  std::unique_ptr<OffscreenRenderer> renderer_;
};

/// Mean contrast over particle pixels, and the share of 16x16 tiles (with particles) below 0.25.
struct Visibility {
  double mean = 0, lowTiles = 1;
  int pixels = 0;
};

Visibility visibility(const Image& a, const Image& b, const Image& c) {
  const Vec3f background = SceneSettings{}.background;
  constexpr int kTile = 16;
  const int tx = (kW + kTile - 1) / kTile, ty = (kH + kTile - 1) / kTile;
  std::vector<double> tileSum(size_t(tx * ty), 0);
  std::vector<int> tileCount(size_t(tx * ty), 0);
  Visibility v;
  double sum = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Vec3f cc = c.at(x, y), bb = b.at(x, y), aa = a.at(x, y);
      if ((cc - background).norm() < 0.15f) continue;  // not a particle pixel of C
      const float denominator = (cc - bb).norm();
      if (denominator < 0.1f) continue;                  // the particle looks like the volume anyway
      const double contrast = std::min(1.5f, (aa - bb).norm() / denominator);
      sum += contrast;
      ++v.pixels;
      const size_t t = size_t((y / kTile) * tx + x / kTile);
      tileSum[t] += contrast;
      ++tileCount[t];
    }
  v.mean = v.pixels ? sum / v.pixels : 0;
  int tiles = 0, low = 0;
  for (size_t t = 0; t < tileSum.size(); ++t) {
    if (tileCount[t] < 4) continue;
    ++tiles;
    if (tileSum[t] / tileCount[t] < 0.25) ++low;
  }
  v.lowTiles = tiles ? double(low) / tiles : 1;
  return v;
}

/// PSNR (dB) of `test` against `reference` over the pixels where either differs from the background.
double objectPsnr(const Image& test, const Image& reference) {
  const Vec3f background = SceneSettings{}.background;
  double se = 0;
  int n = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const Vec3f r = reference.at(x, y), t = test.at(x, y);
      if ((r - background).cwiseAbs().maxCoeff() < 2.0f / 255 && (t - background).cwiseAbs().maxCoeff() < 2.0f / 255)
        continue;
      se += (r - t).squaredNorm() / 3.0;
      ++n;
    }
  EXPECT_GT(n, kW * kH / 20) << "the object covers too little of the image to measure";
  return n && se > 0 ? 10.0 * std::log10(double(n) / se) : 99.0;
}

class UserVolumeRenderTest : public ::testing::Test {
 protected:
  // One directory per process: CTest runs each test of this suite in its own, in parallel.
  static void SetUpTestSuite() {
    volumes_ = test::userVolumes(test::freshDir("user-volumes-" + std::to_string(getpid())).string());
  }
  static std::vector<test::UserVolume> volumes_;
};
std::vector<test::UserVolume> UserVolumeRenderTest::volumes_;

TEST_F(UserVolumeRenderTest, ParticlesShowOverTheVolumeForEveryShape) {
  for (test::UserVolume& u : volumes_) {
    UserScene scene(u);
    for (ParticleShape shape : {ParticleShape::Point, ParticleShape::Disc, ParticleShape::Stroke}) {
      const auto instances = scene.instances(shape);
      const Image a = scene.render(instances, shape, 1.0f, 1.0f);
      const Image b = scene.render({}, shape, 1.0f, 1.0f);
      const Image c = scene.render(instances, shape, 0.0f, 1.0f);
      const Visibility v = visibility(a, b, c);
      const std::string what = u.name + " " + particleShapeName(shape);
      EXPECT_GT(v.pixels, 300) << what;
      EXPECT_GE(v.mean, 0.5) << what;
      EXPECT_LE(v.lowTiles, 0.10) << what;
      std::printf("%-10s %-6s contrast mean %.2f, tiles below 0.25: %.1f %% (%d pixels)\n", u.name.c_str(),
                  particleShapeName(shape).c_str(), v.mean, 100 * v.lowTiles, v.pixels);
    }
  }
}

TEST_F(UserVolumeRenderTest, TheMeasureFailsForVolumesDrawnAsStored) {
  // The measure can fail: drawn as before (raw samples, grey preset, no tolerance), particles on
  // the CT hide behind the bone they lie on (about half show on the MRI, which is not asserted).
  for (test::UserVolume& u : volumes_) {
    if (u.name != "ct-shell") continue;
    UserScene scene(u, true);
    const auto instances = scene.instances(ParticleShape::Point);
    const Visibility v = visibility(scene.render(instances, ParticleShape::Point, 1.0f, 1.0f),
                                    scene.render({}, ParticleShape::Point, 1.0f, 1.0f),
                                    scene.render(instances, ParticleShape::Point, 0.0f, 1.0f));
    EXPECT_LT(v.mean, 0.5) << u.name;
    std::printf("%-10s as stored: contrast mean %.2f, tiles below 0.25: %.1f %%\n", u.name.c_str(), v.mean,
                100 * v.lowTiles);
  }
}

TEST_F(UserVolumeRenderTest, DefaultStepMatchesAFourTimesFinerStep) {
  for (test::UserVolume& u : volumes_) {
    UserScene scene(u);
    const Image coarse = scene.render({}, ParticleShape::Point, 1.0f, 1.0f);
    const Image fine = scene.render({}, ParticleShape::Point, 1.0f, 0.25f);
    const double psnr = objectPsnr(coarse, fine);
    EXPECT_GE(psnr, 40.0) << u.name;
    std::printf("%-10s default step against 4x finer: PSNR %.1f dB\n", u.name.c_str(), psnr);
  }
}

TEST_F(UserVolumeRenderTest, ParticlesLieOnTheLevelSetThePictureShows) {
  for (test::UserVolume& u : volumes_) {
    UserScene scene(u);
    (void)scene.instances(ParticleShape::Point);
    // The picture classifies the same reconstructed field: on it, every particle is within a
    // twentieth of a voxel of its isovalue.
    const VolumeFields& fields = scene.domain().fields();
    const ParticleSet& p = scene.simulation().particles();
    ASSERT_GT(p.size(), 1000u) << u.name;
    double worst = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      float f = 0;
      Vec3f g;
      fields.sample(p.position(i), f, g);
      worst = std::max(worst, std::abs(f - u.iso) / std::max(g.norm(), 1e-12f) / fields.voxel());
    }
    EXPECT_LT(worst, 0.05) << u.name;
  }
}

// Issue 19: the fields are computed by brick, only where the level sets need them. On volumes small
// enough for both, that gives the particles and the picture of fields computed everywhere first,
// bit for bit, for each kind of user volume.
TEST_F(UserVolumeRenderTest, FieldsByBrickDrawWhatFullFieldsDraw) {
  for (test::UserVolume& u : volumes_) {
    UserScene lazy(u), full(u, false, true);
    const auto a = lazy.instances(ParticleShape::Disc), b = full.instances(ParticleShape::Disc);
    ASSERT_EQ(a.size(), b.size()) << u.name;
    const ParticleSet &pa = lazy.simulation().particles(), &pb = full.simulation().particles();
    ASSERT_EQ(pa.size(), pb.size()) << u.name;
    size_t different = 0;
    for (size_t i = 0; i < pa.size(); ++i) different += pa.position(i) != pb.position(i);
    EXPECT_EQ(different, 0u) << u.name;
    const Image ia = lazy.render(a, ParticleShape::Disc, 1.0f, 0.5f), ib = full.render(b, ParticleShape::Disc, 1.0f, 0.5f);
    EXPECT_EQ(ia.rgb, ib.rgb) << u.name;
    EXPECT_LE(lazy.domain().fields().bricksComputed(), full.domain().fields().bricksComputed()) << u.name;
  }
}

}  // namespace
}  // namespace kinvis
