#include "viewer/viewer_app.hpp"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/particles/metrics.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "metrics_json.hpp"
#include "kinvis/api/start_view.hpp"
#include "kinvis/render/view_budget.hpp"

namespace kinvis::app {

namespace {
// The appearance options exactly as batch rendering takes them (render_job.cpp).
void parseLook(const JobOptions& options, ParticleStyle& style, SceneSettings& settings) {
  const RenderSettings parsed = renderSettings(options);
  style = parsed.style;
  settings = parsed.scene;
  if (style.sizePixels <= 0) style.sizePixels = kDefaultParticleSize;
}

// Simulation threads: --threads N, or all cores but one, which is left to drawing (on 2 cores
// this gave 9.2 frames/s + 6.9 steps/s at 100k particles, against 5.3 + 6.2 with both cores).
int simulationThreads(int requested) {
  if (requested > 0) return requested;
  return std::max(1, int(std::thread::hardware_concurrency()) - 1);
}

void checkWritable(const std::string& path) {
  if (!path.empty()) AtomicFile probe(path);  // throws InputError for a missing directory
}
}  // namespace

Viewer::Viewer(const ViewCli& cli, CLI::App& command) : cli_(cli), command_(command) {
  // Everything that can be checked is checked before the window opens.
  if (!cli.script.empty()) script_ = readScript(cli.script);
  const JobOptions& options = cli.job.options;
  const int width = options.render.width, height = options.render.height;
  parseLook(options, live_.style, live_.scene);  // also checks the texture options
  checkWritable(cli.screenshot);
  checkWritable(options.metrics);
  if (!cli.record.empty() && sinkKindOf(cli.record) != SinkKind::Mp4)
    throw InputError(cli.record, "", "--record writes MP4: expected a name ending in .mp4");
  frameLimit_ = options.frames;
  showPanel_ = !cli.hidePanel;
  WindowContext::requireDisplay();
  input_ = loadInput(options);  // before the window: a bad file fails without a flash
  box_ = input_.domain->bounds();
  const bool isSurface = dynamic_cast<const SurfaceDomain*>(input_.domain.get()) != nullptr;
  checkSurfaceTexture(options.render.texture, isSurface);
  checkColorModes(options.render.style.colorModes, isSurface, "color");

  window_ = std::make_unique<WindowContext>(width, height, "kinvis view - " + options.input,
                                            /*vsync=*/frameLimit_ == 0);
  log::debug("viewer OpenGL: " + window_->renderer());
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working directory
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 4.0f;
  if (!ImGui_ImplGlfw_InitForOpenGL(window_->window(), true) ||
      !ImGui_ImplOpenGL3_Init("#version 450 core"))
    throw InputError("display", "",
                     "cannot start the panel's OpenGL backend (libGL.so.1 missing?)");

  openSession(cli, /*reuseInput=*/true);
  if (!cli.record.empty()) startRecording(cli.record);
}

Viewer::~Viewer() {
  ptfBuilder_.reset();
  worker_.reset();
  recorder_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  scene_.reset();  // GL objects go before the context
  textureGl_.clear();
}

void Viewer::openSession(const ViewCli& cli, bool reuseInput) {
  const JobOptions& options = cli.job.options;
  worker_.reset();
  if (!reuseInput) {
    scene_.reset();
    textures_.reset();
    textureGl_.clear();
    input_ = loadInput(options);
    box_ = input_.domain->bounds();
  }
  int w = 0, h = 0;
  window_->framebufferSize(w, h);
  width_ = w, height_ = h;  // scripted actions of frame 0 run before the first frame is drawn
  camera_ = std::make_unique<CameraControl>(
      box_, options.render.camera, h > 0 ? float(w) / float(h) : 1.0f, viewConventionOf(input_));
  // --particles and --particle-size from the start view if not given.
  SimulationSetup setup = options.simulation;
  setup.down = -camera_->camera().up;  // the turntable keeps its up: "prefer" runs down the screen
  float particleSize = options.render.style.sizePixels;
  const std::string chosen = applyParticleDefaults(setup.options.particles, particleSize, *input_.domain,
                                                   camera_->view(std::max(w, 8), std::max(h, 8)));
  std::unique_ptr<Simulation> sim = makeSimulation(setup, input_.domain);
  if (!chosen.empty()) log::info(chosen);

  live_.rules.clear();
  for (auto& r : sim->rules()) {
    auto mirror = makeRule(r->name());
    mirror->enabled = r->enabled;
    auto from = r->params();
    auto to = mirror->params();
    for (size_t k = 0; k < from.size() && k < to.size(); ++k) *to[k].value = *from[k].value;
    live_.rules.push_back(std::move(mirror));
  }
  const SimulationOptions& o = sim->options();
  live_.budget = o.particles;
  live_.seed = o.seed;
  live_.speed = sim->speed();
  live_.lifetime = o.lifetime;
  live_.flockRadius = o.flockRadius;
  live_.repelRadius = o.repelRadius;
  live_.viewBudget = options.render.viewBudget;
  live_.lockStep = cli.lockStep;
  live_.stepsPerFrame = options.render.stepsPerFrame;
  parseLook(options, live_.style, live_.scene);
  live_.style.sizePixels = particleSize;
  live_.tf = options.tf;

  const SurfaceTextureSettings& t = options.render.texture;
  if (textures_ && (t.length != textureCli_.length || t.density != textureCli_.density || t.width != textureCli_.width ||
                    t.size != textureCli_.size)) {  // a preset changed them: textures made anew
    textureGl_.clear();
    textures_.reset();
    scene_.reset();
  }
  textureCli_ = t;
  if (!scene_) {
    SceneContent content;
    const auto* surface = dynamic_cast<const SurfaceDomain*>(input_.domain.get());
    content.mesh = surface ? &surface->mesh() : nullptr;
    if (textures_) content.atlasMesh = &textures_->atlasMesh();
    content.volume = input_.volume.get();
    const auto* volumeDomain = dynamic_cast<const VolumeDomain*>(input_.domain.get());
    content.fields = volumeDomain ? &volumeDomain->fields() : nullptr;
    if (content.volume) content.tf = renderingTf(live_.tf, input_);
    scene_ = std::make_unique<SceneRenderer>(content);
  } else if (input_.volume) {
    scene_->setTransferFunction(renderingTf(live_.tf, input_));
  }
  live_.surfaceTexture = "none";
  setSurfaceTexture(options.render.texture.spec);
  appearance_.reset();
  appearance_.setStyle(live_.style);
  styleChanged_ = true;
  front_.reset();
  instances_.clear();
  resetTfEditor();
  if (!reuseInput) histogram_.clear();
  ++session_;  // a PTF rebuild still running is for the previous session's domain
  ptfEdited_ = false;
  resetPtfEditor();
  budgetViewValid_ = false;
  worker_ = std::make_unique<SimulationWorker>(std::move(sim), simulationThreads(options.threads),
                                               paused_ || live_.lockStep);
}

void Viewer::setSurfaceTexture(const std::string& spec) {
  const auto* surface = dynamic_cast<const SurfaceDomain*>(input_.domain.get());
  SurfaceTextureSettings cli = textureCli_;
  cli.spec = spec;
  checkSurfaceTexture(cli, surface != nullptr);
  live_.surfaceTexture = spec;
  live_.scene.surfaceTexture = nullptr;
  if (spec == "none") return;
  if (!textures_) {  // the atlas mesh replaces the plain mesh once, for every texture after
    textures_ = std::make_unique<SurfaceTextureCache>(
        std::dynamic_pointer_cast<const SurfaceDomain>(input_.domain), textureCli_);
    SceneContent content;
    content.atlasMesh = &textures_->atlasMesh();
    scene_ = std::make_unique<SceneRenderer>(content);
  }
  auto& gl = textureGl_[spec];
  if (!gl) gl = std::make_unique<SurfaceTextureGl>(textures_->image(spec), textures_->size());
  oriented_ = {gl->id(), textureCli_.strength};
  live_.scene.surfaceTexture = &oriented_;
}

void Viewer::status(const std::string& message) {
  status_ = message;
  log::info(message);
}

void Viewer::run() {
  Stopwatch clock;
  long framesAtStart = frame_;
  double rateStart = 0;
  long rateFrames = 0;
  uint64_t rateSteps = 0;
  bool shotTaken = false;
  while (!quit_ && !window_->shouldClose()) {
    const bool last = frameLimit_ > 0 && frame_ + 1 >= frameLimit_;
    if (last && !cli_.screenshot.empty()) screenshots_.push_back(cli_.screenshot), shotTaken = true;
    frame();
    ++rateFrames;
    const double now = clock.seconds();
    if (now - rateStart >= 0.5) {
      // Steps/s from the step count: right in lock step too, where the worker idles between frames.
      const uint64_t steps = worker_->steps();
      framesPerSecond_ = double(rateFrames) / (now - rateStart);
      stepsPerSecond_ = steps >= rateSteps ? double(steps - rateSteps) / (now - rateStart) : 0.0;
      rateStart = now;
      rateFrames = 0;
      rateSteps = steps;
    }
    if (frameLimit_ > 0 && frame_ >= frameLimit_) break;
  }
  if (!cli_.screenshot.empty() && !shotTaken) {  // closed by hand or by `quit`: one more frame
    screenshots_.push_back(cli_.screenshot);
    frame();
  }
  const double seconds = clock.seconds();
  stopRecording();
  finishPtfEdits();  // the metrics describe the last PTF asked for
  const long frames = frame_ - framesAtStart;
  char line[256];
  std::snprintf(
      line, sizeof line,
      "viewer: %ld frames in %.2f s (%.1f frames/s), %llu steps (%.1f steps/s), %zu particles",
      frames, seconds, seconds > 0 ? double(frames) / seconds : 0.0,
      (unsigned long long)worker_->steps(),
      worker_->steppingSeconds() > 0 ? double(worker_->steps()) / seconds : 0.0,
      front_ ? front_->particles.size() : size_t(0));
  log::info(line);
  overallFps_ = seconds > 0 ? double(frames) / seconds : 0.0;
  writeMetrics();
}

void Viewer::frame() {
  window_->pollEvents();
  while (nextAction_ < script_.size() && script_[nextAction_].frame <= frame_)
    runAction(script_[nextAction_++]);
  pollPtfRebuild(/*inFrame=*/true);
  int w = 0, h = 0;
  window_->framebufferSize(w, h);
  if (w <= 0 || h <= 0) {  // minimised: nothing to draw
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ++frame_;
    return;
  }
  width_ = w, height_ = h;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  handleInput();

  const CameraView view = camera_->view(w, h);
  lastView_ = view;
  if (live_.lockStep) {
    if (!paused_) worker_->requestSteps(live_.stepsPerFrame);
    worker_->waitIdle();
  }
  const bool fresh = worker_->takeLatest(front_);
  updateInstances(view, fresh);
  if (std::string e = worker_->takeError(); !e.empty()) status("simulation: " + e);

  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  scene_->draw(view, live_.scene, instances_, box_.diagonal());
  // What is visible depends only on the view (the shape is static): read the depth when it moved.
  const Mat4f clip = view.clipFromWorld();
  if (!depth_ || clip != depthView_) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    depth_ = readDepth(w, h);
    depthView_ = clip;
  }
  if (live_.viewBudget) {
    pushViewBudget(view);
  } else if (budgetViewValid_) {
    worker_->post([](std::unique_ptr<Simulation>& sim) { setViewBudget(*sim, nullptr); });
    budgetViewValid_ = false;
  }
  if (front_) inView_ = fractionInView(front_->particles, visibleRegion(view));
  if (recorder_) {
    if (w < recordWidth_ || h < recordHeight_) {
      status("recording stopped: the window became smaller than the video");
      stopRecording();
    } else {
      Image image;
      readWindow(image, recordWidth_, recordHeight_);
      recorder_->write(image);
      ++recordedFrames_;
    }
  }
  if (showPanel_) drawPanel();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  for (const std::string& path : screenshots_) {
    try {
      Image image;
      readWindow(image, w, h);
      writePng(image, path);
      status("screenshot: " + path);
    } catch (const InputError& e) {
      status(e.what());
    }
  }
  screenshots_.clear();
  window_->swapBuffers();
  ++frame_;
}

void Viewer::handleInput() {
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureMouse) {
    const ImVec2 d = io.MouseDelta;
    const bool moved = d.x != 0 || d.y != 0;
    const bool panDrag =
        ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2) || (ImGui::IsMouseDown(0) && io.KeyShift);
    if (moved && panDrag)
      camera_->pan(d.x, d.y, height_);
    else if (moved && ImGui::IsMouseDown(0))
      camera_->orbit(d.x, d.y);
    if (io.MouseWheel != 0) camera_->zoom(std::pow(1.15f, io.MouseWheel));
  }
  if (io.WantTextInput) return;
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) setPaused(!paused_);
  if (ImGui::IsKeyPressed(GLFW_KEY_N)) singleStep(1);
  if (ImGui::IsKeyPressed(GLFW_KEY_S, false)) requestScreenshot(shotPath_);
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false))
    camera_->reset(height_ > 0 ? float(width_) / float(height_) : 1.0f);
  if (ImGui::IsKeyPressed(GLFW_KEY_H, false)) showPanel_ = !showPanel_;
  if (ImGui::IsKeyPressed(GLFW_KEY_V, false))
    recorder_ ? stopRecording() : startRecording(videoPath_);
  if (ImGui::IsKeyPressed(GLFW_KEY_B, false)) live_.viewBudget = !live_.viewBudget;
  if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false) || ImGui::IsKeyPressed(GLFW_KEY_Q, false))
    quit_ = true;
  int count = 0;
  const char* const* names = standardViewNames(count);
  for (int k = 0; k < count && k < 9; ++k)
    if (ImGui::IsKeyPressed(GLFW_KEY_1 + k, false)) camera_->standardView(names[k]);
}

void Viewer::updateInstances(const CameraView& view, bool fresh) {
  if (!front_) return;
  const bool viewChanged = view.viewFromWorld != instancesView_;
  const bool strokes = live_.style.shape == ParticleShape::Stroke;
  // Strokes keep their tails in the appearance history: update them once per new state only.
  if (!(fresh || styleChanged_ || (viewChanged && !strokes))) return;
  instancesView_ = view.viewFromWorld;
  styleChanged_ = false;
  ViewInfo info{view.eye, view.lightDirWorld, view.worldPerPixel};
  // Strokes are not recomputed for a new view alone, so they keep the far side too.
  info.hiddenSide = strokes || !scene_ ? 0.f : scene_->hiddenSideSign(view);
  const bool density = live_.style.shape == ParticleShape::Density;
  appearance_.update(front_->particles, front_->frames, info, instances_,
                     density ? front_->density.data() : nullptr);
}

void Viewer::readWindow(Image& image, int width, int height) const {
  window_->readBackBuffer(image, width, height);
}

ViewRegion Viewer::visibleRegion(const CameraView& view) const {
  return ViewRegion(view, 0.0f, depth_, 0.01f * box_.diagonal());
}

void Viewer::writeMetrics() {
  if (cli_.job.options.metrics.empty()) return;
  const double seconds = worker_->steppingSeconds();
  std::unique_ptr<Simulation> sim = worker_->stop();
  const SimulationMetrics m = measure(*sim);
  nlohmann::json j = metricsJson(m, *sim, seconds);
  j["frames"] = frame_;
  j["frames_per_second"] = overallFps_;
  j["in_view_fraction"] = fractionInView(sim->particles(), visibleRegion(lastView_));
  j["view_budget"] = live_.viewBudget;
  j["ptf_rebuilds"] = ptfRebuilds_;
  j["ptf_rebuild_frames"] = ptfRebuildFrames_;
  j["ptf_rebuild_seconds"] = ptfRebuildSeconds_;
  writeFileAtomic(cli_.job.options.metrics, j.dump(2) + "\n");
  worker_ =
      std::make_unique<SimulationWorker>(std::move(sim), simulationThreads(cli_.job.options.threads), true);
}

void runViewer(const ViewCli& cli, CLI::App& command) {
  Viewer viewer(cli, command);
  viewer.run();
}

}  // namespace kinvis::app
