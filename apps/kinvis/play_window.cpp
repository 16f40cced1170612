// The playback window of `kinvis play DIR`: the bake loops on the shape while the user rotates
// (left drag), pans (right drag), zooms (wheel), changes the particle density and, for volumes,
// the particle TF — all without any simulation (Sec. V). `--frames N --screenshot FILE` runs it
// unattended.
#include <epoxy/gl.h>
// epoxy before GLFW, which would otherwise bring in the system GL header
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <cmath>
#include <cstdlib>

#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/render/image.hpp"
#include "kinvis/render/window_context.hpp"
#include "play_options.hpp"
#include "render_job.hpp"
#include "viewer/camera_control.hpp"
#include "viewer/control_point_editor.hpp"

namespace kinvis::app {

namespace {

class PlayWindow {
 public:
  explicit PlayWindow(const PlayCli& cli) : cli_(cli) {
    if (!cli.screenshot.empty()) AtomicFile probe(cli.screenshot);
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
      throw InputError("display", "", "no display to open a window on (DISPLAY is not set); use kinvis play DIR -o OUT.mp4");
    }
    data_ = loadBakeShared(cli.dir, /*withTracks=*/true);  // tracks too: the panel can switch to them
    options_ = playOptions(cli.options, *data_);
    play_ = options_.play, settings_ = options_.scene;
    const int width = options_.width, height = options_.height;
    if (data_->isVolume()) {
      histogram_ = valueHistogram(*data_->volume, 96);
      resetPtfPoints(play_.ptf ? *play_.ptf : ParticleTransferFunction::everywhere(*data_->volume));
    }
    fps_ = float(options_.fps > 0 ? options_.fps : data_->fps);
    window_ = std::make_unique<WindowContext>(width, height, "kinvis play - " + cli.dir,
                                              options_.frames == 0);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForOpenGL(window_->window(), true) || !ImGui_ImplOpenGL3_Init("#version 450 core")) {
      throw InputError("display", "", "cannot start the panel's OpenGL backend (libGL.so.1 missing?)");
    }
    player_ = std::make_unique<BakePlayer>(data_, *options_.tf);
    camera_ = std::make_unique<CameraControl>(
        data_->bounds, options_.camera.empty() ? data_->camera : options_.camera,
        float(width) / float(height), data_->view);
  }

  ~PlayWindow() {
    player_.reset();  // GL objects before the context
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }

  void run() {
    Stopwatch clock;
    double last = 0, playhead = options_.startFrame;
    int drawn = 0;
    while (!window_->shouldClose()) {
      window_->pollEvents();
      const double now = clock.seconds();
      if (!paused_)
        playhead += options_.frames > 0 ? 1.0 : (now - last) * fps_;  // unattended: one frame each
      last = now;
      const bool lastFrame = options_.frames > 0 && drawn + 1 >= options_.frames;
      drawFrame(int(std::floor(playhead)), lastFrame);
      if (++drawn >= options_.frames && options_.frames > 0) break;
    }
    if (drawn > 0) {
      char line[120];
      std::snprintf(line, sizeof line, "played %d frames at %.1f frames/s", drawn, drawn / clock.seconds());
      log::info(line);
    }
  }

 private:
  void drawFrame(int frame, bool lastFrame) {
    int w = 0, h = 0;
    window_->framebufferSize(w, h);
    if (w <= 0 || h <= 0) return;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handleInput(h);
    Stopwatch watch;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, w, h);
    const int loopFrame = ((frame % data_->frames) + data_->frames) % data_->frames;
    player_->draw(camera_->view(w, h), settings_, loopFrame, play_);
    frameMs_ = 0.9 * frameMs_ + 0.1 * watch.seconds() * 1000;
    if (showPanel_) drawPanel(loopFrame);
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (lastFrame && !cli_.screenshot.empty()) {
      Image image;
      window_->readBackBuffer(image, w, h);
      writePng(image, cli_.screenshot);
    }
    window_->swapBuffers();
  }

  void handleInput(int height) {
    const ImGuiIO& io = ImGui::GetIO();
    if (!io.WantCaptureMouse) {
      const ImVec2 d = io.MouseDelta;
      const bool moved = d.x != 0 || d.y != 0;
      if (moved && (ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2))) {
        camera_->pan(d.x, d.y, height);
      } else if (moved && ImGui::IsMouseDown(0)) {
        camera_->orbit(d.x, d.y);
      }
      if (io.MouseWheel != 0) camera_->zoom(std::pow(1.15f, io.MouseWheel));
    }
    if (io.WantTextInput) return;
    if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) paused_ = !paused_;
    if (ImGui::IsKeyPressed(GLFW_KEY_H, false)) showPanel_ = !showPanel_;
    if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) {
      int w = 0, h = 0;
      window_->framebufferSize(w, h);
      camera_->reset(h > 0 ? float(w) / float(h) : 1.0f);
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false) || ImGui::IsKeyPressed(GLFW_KEY_Q, false)) window_->requestClose();
  }

  void drawPanel(int frame) {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(300, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("kinvis play");
    ImGui::Text("%s bake, loop frame %d / %d", data_->manifest.kind.c_str(), frame + 1, data_->frames);
    ImGui::Text("%.1f ms per frame, %.1f MB of textures", frameMs_, double(player_->gpuBytes()) / 1e6);
    ImGui::Checkbox("pause (space)", &paused_);
    ImGui::SliderFloat("loop fps", &fps_, 1.0f, 120.0f, "%.0f");
    const float lowest = data_->isVolume() ? 0.0f : levelDensity(data_->levels - 1);
    ImGui::SliderFloat("density", &play_.density, play_.tracks ? 0.0f : lowest, 1.0f, "%.2f");
    ImGui::Checkbox("tracks as particles", &play_.tracks);
    ImGui::ColorEdit3("particles", play_.particleColor.data());
    if (data_->isVolume()) {
      ImGui::Separator();
      drawPtfEditor();
      ImGui::SliderFloat("volume opacity", &settings_.volume.opacityScale, 0.0f, 4.0f);
    } else {
      ImGui::ColorEdit3("surface", settings_.surface.color.data());
      ImGui::Checkbox("Gooch shading", &settings_.surface.gooch);
    }
    ImGui::TextDisabled("drag: rotate, right drag: pan, wheel: zoom");
    ImGui::TextDisabled("space: pause, r: reset view, h: hide panel, q: quit");
    ImGui::End();
  }

  // The particle TF editor (Sec. V-B: chosen at playback, no re-bake): the same control-point
  // widget as the viewer's, over the histogram; every edit applies on the next frame.
  void drawPtfEditor() {
    const auto [lo, hi] = data_->volume->valueRange();
    static const ControlPointLook look{"particle TF: which values show particles", IM_COL32(255, 150, 40, 255),
                                       IM_COL32(70, 90, 140, 255), IM_COL32(255, 150, 40, 70), 2};
    if (ptfEditor_.draw("ptf", ptfPoints_, histogram_, lo, hi, look).changed) {
      try {
        play_.ptf = ptfFromControlPoints(ptfPoints_);
      } catch (const std::exception&) {
        // points moved past each other in the middle of a drag: keep the last valid PTF
      }
    }
    if (ImGui::Button("all values")) resetPtfPoints(ParticleTransferFunction::everywhere(*data_->volume));
  }

  void resetPtfPoints(const ParticleTransferFunction& ptf) {
    ptfPoints_.clear();
    ptfEditor_.reset();
    for (size_t k = 0; k < ptf.scalars().size(); ++k) {
      ptfPoints_.push_back({ptf.scalars()[k], float(ptf.weights()[k]), IM_COL32(255, 150, 40, 255)});
    }
    play_.ptf = ptf;
  }

  const PlayCli& cli_;
  PlayOptions options_;  ///< as given, with the bake's defaults
  std::shared_ptr<const BakeData> data_;
  PlaySettings play_;
  SceneSettings settings_;
  ControlPointEditor ptfEditor_;
  std::vector<ControlPoint> ptfPoints_;
  std::vector<float> histogram_;
  std::unique_ptr<WindowContext> window_;
  std::unique_ptr<BakePlayer> player_;
  std::unique_ptr<CameraControl> camera_;
  bool paused_ = false, showPanel_ = true;
  float fps_ = 30;
  double frameMs_ = 0;
};

}  // namespace

void runPlayWindow(const PlayCli& cli) {
  PlayWindow window(cli);
  window.run();
}

}  // namespace kinvis::app
