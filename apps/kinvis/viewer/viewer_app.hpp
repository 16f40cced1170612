#pragma once
// The viewer's state and main loop (internal to `kinvis view`; see viewer.hpp). Split by concept:
// viewer_app.cpp (loop, input, outputs), viewer_panel.cpp (the ImGui panel),
// viewer_actions.cpp (script actions, presets, live changes pushed to the simulation).
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kinvis/core/timer.hpp"
#include "kinvis/look/appearance.hpp"
#include "kinvis/particles/rule.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/render/surface_texture_gl.hpp"
#include "kinvis/render/window_context.hpp"
#include "kinvis/api/job_options.hpp"
#include "viewer/camera_control.hpp"
#include "viewer/control_point_editor.hpp"
#include "viewer/ptf_rebuilder.hpp"
#include "viewer/sim_worker.hpp"
#include "kinvis/render/view_budget.hpp"
#include "viewer/viewer.hpp"
#include "viewer/viewer_script.hpp"

namespace kinvis::app {

/// What the panel edits. Rules are a mirror (own Rule objects): the UI changes them and pushes
/// copies to the simulation thread, so it never touches the running simulation.
struct LiveSettings {
  std::vector<std::unique_ptr<Rule>> rules;
  size_t budget = 0;
  uint64_t seed = 1;
  float speed = 0;                               ///< world units per step
  float lifetime = 0;                            ///< mean lifetime, steps (0 = forever)
  float flockRadius = 2.5f, repelRadius = 1.5f;  ///< mean spacings
  bool viewBudget = true;
  bool lockStep = false;
  int stepsPerFrame = 1;
  ParticleStyle style;
  SceneSettings scene;
  std::string tf;  ///< volume rendering TF (file or preset), "" = by input
  std::string surfaceTexture = "none";  ///< --surface-texture shown now (Sec. VIII)
};

/// The rule called `name` in `rules`, or nullptr.
Rule* findRule(std::vector<std::unique_ptr<Rule>>& rules, const std::string& name);

/// The interactive viewer.
class Viewer {
 public:
  Viewer(const ViewCli& cli, CLI::App& command);
  ~Viewer();
  /// Runs the main loop until the window closes or the frame limit is reached.
  void run();

  // Actions shared by the panel, the keyboard and scripts (viewer_actions.cpp).
  void pushRules();  ///< copies the rule mirror to the simulation
  void pushSpeed();
  void pushLifetime();
  void rebuildSimulation();  ///< budget, seed or radii changed: new particles
  void pushViewBudget(const CameraView& view);
  void setPaused(bool paused);
  void singleStep(int steps);
  void requestScreenshot(const std::string& path);
  void startRecording(const std::string& path);
  void stopRecording();
  void savePreset(const std::string& path);
  void loadPreset(const std::string& path);
  void runAction(const ScriptAction& action);
  /// Sets the PTF from a `ptf` script argument ("iso": isovalues; "points": scalar, weight
  /// pairs, absolute scalars) and starts its rebuild (viewer_ptf_editor.cpp).
  void setPtf(const std::string& kind, const std::vector<double>& numbers);
  /// Shows oriented texture `spec` (a --surface-texture value); each is computed once, then cached.
  void setSurfaceTexture(const std::string& spec);

 private:
  void openSession(const ViewCli& cli, bool reuseInput);
  void frame();
  void handleInput();
  void drawPanel();
  void drawTfEditor();  ///< viewer_tf_editor.cpp
  void resetTfEditor();
  void prepareTfEditor();  ///< histogram and the TF's points in absolute scalars
  void prepareHistogram();  ///< log-count histogram of the volume's values, once
  void drawPtfEditor();     ///< viewer_ptf_editor.cpp
  void resetPtfEditor();    ///< the editor shows the PTF of the current domain
  void requestPtf(const ParticleTransferFunction& ptf);  ///< starts a domain rebuild
  /// Sends a debounced edit to the rebuilder and swaps a finished domain into the simulation.
  void pollPtfRebuild(bool inFrame);
  void finishPtfEdits();  ///< blocks until the last PTF edit is in the simulation
  /// Adds a TF control point (absolute scalar, opacity in [0,1]) and applies the TF; its index.
  int addTfPoint(double scalar, float opacity);
  void updateInstances(const CameraView& view, bool newState);
  void readWindow(Image& image, int width, int height) const;
  void writeMetrics();
  ViewRegion visibleRegion(const CameraView& view) const;  ///< frustum, no margin, and depth
  void status(const std::string& message);

  ViewCli cli_;
  CLI::App& command_;
  std::unique_ptr<WindowContext> window_;
  LoadedInput input_;
  Box3 box_;
  std::unique_ptr<SceneRenderer> scene_;
  std::unique_ptr<SurfaceTextureCache> textures_;  // atlas built on the first texture asked for
  std::map<std::string, std::unique_ptr<SurfaceTextureGl>> textureGl_;
  SurfaceOrientedTexture oriented_;
  SurfaceTextureSettings textureCli_;  // the texture parameters textures_ was made with
  std::unique_ptr<SimulationWorker> worker_;
  std::unique_ptr<SimSnapshot> front_;
  std::unique_ptr<CameraControl> camera_;
  Appearance appearance_;
  std::vector<ParticleInstance> instances_;
  LiveSettings live_;
  bool paused_ = false, showPanel_ = true, styleChanged_ = true;
  bool budgetViewValid_ = false;
  Mat4f budgetView_ = Mat4f::Zero();
  std::shared_ptr<const DepthMap> depth_;  // depth of the frame drawn for depthView_
  Mat4f depthView_ = Mat4f::Zero();

  std::vector<float> histogram_;                   // of the volume's values, log counts in [0, 1]
  std::pair<float, float> valueRange_{0.f, 1.f};   // of the volume's values, with histogram_
  std::vector<TransferFunction::Point> tfPoints_;  // the TF being edited, absolute scalars
  bool tfEditValid_ = false, tfEdited_ = false;
  ControlPointEditor tfEditor_, ptfEditor_;

  std::vector<ControlPoint> ptfPoints_;       // the PTF being edited, absolute scalars
  std::unique_ptr<PtfRebuilder> ptfBuilder_;  // started by the first PTF edit
  bool ptfEdited_ = false;                    // input_.domain's PTF is not the command line's
  bool ptfPending_ = false, ptfApplyNow_ = false;
  double ptfChangedAt_ = 0;  // clock_ seconds of the last edit not yet sent
  std::string ptfPeaksText_;
  long session_ = 0;  // openSession count: a rebuild for an older session is dropped
  long ptfRebuilds_ = 0, ptfRebuildFrames_ = 0;
  double ptfRebuildSeconds_ = 0;
  Stopwatch clock_;

  std::vector<ScriptAction> script_;
  size_t nextAction_ = 0;
  long frame_ = 0, frameLimit_ = 0;
  bool quit_ = false;

  std::vector<std::string> screenshots_;  // written after this frame's panel is drawn
  std::unique_ptr<FrameSink> recorder_;
  std::string recordPath_;
  int recordWidth_ = 0, recordHeight_ = 0;
  long recordedFrames_ = 0;

  double framesPerSecond_ = 0, stepsPerSecond_ = 0, overallFps_ = 0, inView_ = 0;
  CameraView lastView_{};                // the view of the last frame drawn
  Mat4f instancesView_ = Mat4f::Zero();  // the view the instances were computed for
  std::string status_;
  std::string presetPath_ = "kinvis-preset.toml", shotPath_ = "kinvis-view.png",
              videoPath_ = "kinvis-view.mp4";
  int width_ = 0, height_ = 0;  // framebuffer size of the last frame
};

}  // namespace kinvis::app
