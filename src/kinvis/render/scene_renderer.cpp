#include "kinvis/render/scene_renderer.hpp"

#include <exception>
#include <future>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/parallel.hpp"

namespace kinvis {

SceneRenderer::SceneRenderer(const TriMesh* mesh) : SceneRenderer(SceneContent{mesh, nullptr, {}, nullptr}) {}

SceneRenderer::SceneRenderer(const SceneContent& content) {
  if (content.atlasMesh) {
    surface_ = std::make_unique<SurfacePass>(*content.atlasMesh);
  } else if (content.mesh) {
    surface_ = std::make_unique<SurfacePass>(*content.mesh);
  }
  particles_ = std::make_unique<ParticlePass>();
  occlusion_ = std::make_unique<OcclusionTiles>();
  setVolume(content);
}

void SceneRenderer::setVolume(const SceneContent& content) {
  volume_.reset();  // the old textures go before the new ones are made
  if (content.volume) volume_ = std::make_unique<VolumePass>(*content.volume, content.tf, content.fields);
}

void SceneRenderer::setTransferFunction(const TransferFunction& tf) {
  if (volume_) volume_->setTransferFunction(tf);
}

void SceneRenderer::draw(const CameraView& view, const SceneSettings& settings,
                         const std::vector<ParticleInstance>& instances, float sceneDiagonal) {
  drawDepth(view, settings, instances, sceneDiagonal);
  if (volume_) volume_->draw(view, settings.volume);
}

void SceneRenderer::drawDepth(const CameraView& view, const SceneSettings& settings,
                              const std::vector<ParticleInstance>& instances, float sceneDiagonal) {
  glClearColor(settings.background.x(), settings.background.y(), settings.background.z(), 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (surface_) surface_->draw(view, settings.surface, settings.surfaceParticles, settings.surfaceTexture);
  const float bias = settings.depthBias > 0 ? settings.depthBias : 0.003f * sceneDiagonal;
  // Particles the surface hides entirely are dropped before rasterisation.
  const bool occlusion = surface_ && settings.occlusionCulling && !instances.empty();
  if (occlusion) occlusion_->build(view.width, view.height);
  // Over a volume every shape writes its depth (strokes too), so the rays stop in front of it.
  particles_->draw(view, settings.shape, instances, bias, occlusion ? occlusion_.get() : nullptr,
                   volume_ != nullptr);
}

OffscreenRenderer::OffscreenRenderer(int width, int height, const TriMesh* mesh)
    : OffscreenRenderer(width, height, SceneContent{mesh, nullptr, {}, nullptr}) {}

OffscreenRenderer::OffscreenRenderer(int width, int height, const SceneContent& content) {
  context_ = std::make_unique<EglContext>();
  target_ = std::make_unique<Framebuffer>(width, height);
  scene_ = std::make_unique<SceneRenderer>(content);
}

void OffscreenRenderer::render(const CameraView& view, const SceneSettings& settings,
                               const std::vector<ParticleInstance>& instances,
                               float sceneDiagonal, Image& image) {
  target_->bind();
  scene_->draw(view, settings, instances, sceneDiagonal);
  target_->read(image);
}

void OffscreenRenderer::runBeside(const std::function<void(SceneRenderer&)>& onContext,
                                  const std::function<void()>& here) {
  const int threads = threadCount();
  context_->release();
  auto done = std::async(std::launch::async, [&, threads] {
    // The caller may hold ClassicNumbers (a Python host with a comma locale): so does this thread.
    const ClassicNumbers classic;
    setThreadCount(threads);
    context_->makeCurrent();
    struct Release {
      EglContext& context;
      ~Release() { context.release(); }
    } release{*context_};
    onContext(*scene_);
  });
  std::exception_ptr failed;
  try {
    here();
  } catch (...) {
    failed = std::current_exception();
  }
  done.wait();
  context_->makeCurrent();
  done.get();
  if (failed) std::rethrow_exception(failed);
}

void OffscreenRenderer::renderDepth(const CameraView& view, const SceneSettings& settings,
                                    const std::vector<ParticleInstance>& instances, float sceneDiagonal) {
  target_->bind();
  scene_->drawDepth(view, settings, instances, sceneDiagonal);
}

}  // namespace kinvis
