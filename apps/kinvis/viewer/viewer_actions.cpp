// The viewer's actions, shared by the panel, the keyboard and scripts: live changes pushed to the
// simulation thread, outputs (screenshot, recording) and presets.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>

#include "kinvis/api/option_schema.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/rng.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "preset.hpp"
#include "kinvis/render/view_budget.hpp"
#include "viewer/viewer_app.hpp"

namespace kinvis::app {

namespace {

struct RuleValues {
  std::string name;
  bool enabled;
  std::vector<float> values;  ///< in the order of Rule::params()
};

std::vector<RuleValues> ruleValues(const std::vector<std::unique_ptr<Rule>>& rules) {
  std::vector<RuleValues> out;
  for (const auto& r : rules) {
    RuleValues v{r->name(), r->enabled, {}};
    for (const RuleParam& p : r->params()) v.values.push_back(*p.value);
    out.push_back(std::move(v));
  }
  return out;
}

void applyRuleValues(Simulation& sim, const std::vector<RuleValues>& values) {
  for (const RuleValues& v : values) {
    Rule* rule = sim.rule(v.name);
    if (!rule) continue;
    rule->enabled = v.enabled;
    std::vector<RuleParam> params = rule->params();
    for (size_t k = 0; k < params.size() && k < v.values.size(); ++k)
      *params[k].value = v.values[k];
  }
}

std::string colorText(const Vec3f& c) {
  return shortestFloat(c.x()) + "," + shortestFloat(c.y()) + "," + shortestFloat(c.z());
}

std::string colorModesText(uint32_t modes) {
  std::string out;
  const std::pair<uint32_t, const char*> names[] = {{kColorLighting, "lighting"},
                                                    {kColorDirection, "direction"},
                                                    {kColorCurvature, "curvature"},
                                                    {kColorGradient, "gradient"}};
  for (const auto& [bit, name] : names)
    if (modes & bit) out += (out.empty() ? "" : "+") + std::string(name);
  return out.empty() ? "constant" : out;
}

// The keys savePreset writes from the live state (the schema's live options, and what is not an
// option of the schema); other options given to `view` are copied.
const std::vector<std::string> kLiveKeys = [] {
  std::vector<std::string> keys{"input", "preset", "help"};
  for (const OptionSpec& spec : optionSchema())
    if (spec.live) keys.push_back(commandLineSpelling(spec.name).substr(2));
  return keys;
}();

}  // namespace

Rule* findRule(std::vector<std::unique_ptr<Rule>>& rules, const std::string& name) {
  for (auto& r : rules)
    if (r->name() == name) return r.get();
  return nullptr;
}

void Viewer::pushRules() {
  worker_->post([values = ruleValues(live_.rules)](std::unique_ptr<Simulation>& sim) {
    applyRuleValues(*sim, values);
  });
}

void Viewer::pushSpeed() {
  worker_->post([speed = live_.speed](std::unique_ptr<Simulation>& sim) { sim->setSpeed(speed); });
}

void Viewer::pushLifetime() {
  worker_->post([lifetime = live_.lifetime](std::unique_ptr<Simulation>& sim) {
    const float old = sim->options().lifetime;
    sim->setLifetime(lifetime);
    // Living particles keep their phase: lifetimes and ages scale with the mean; from
    // "forever" they draw fresh ones, so they do not all die in the same step.
    ParticleSet& p = sim->mutableParticles();
    for (size_t i = 0; i < p.size(); ++i) {
      if (lifetime <= 0) {
        p.lifetime[i] = 0;
      } else if (old > 0) {
        p.lifetime[i] *= lifetime / old;
        p.age[i] *= lifetime / old;
      } else {
        Rng rng(sim->options().seed, p.id[i], 0x11fe);
        p.lifetime[i] = lifetime * (0.5f + rng.uniform());
        p.age[i] = rng.uniform() * p.lifetime[i];
      }
    }
  });
}

void Viewer::rebuildSimulation() {
  SimulationOptions o;
  o.particles = live_.budget;
  o.seed = live_.seed;
  o.speed = live_.speed;
  o.lifetime = live_.lifetime;
  o.flockRadius = live_.flockRadius;
  o.repelRadius = live_.repelRadius;
  const bool budget = live_.viewBudget;
  const ViewRegion region = budgetRegion(lastView_, box_.diagonal(), depth_);
  worker_->post([domain = input_.domain, o, values = ruleValues(live_.rules), budget,
                 region](std::unique_ptr<Simulation>& sim) {
    auto next = std::make_unique<Simulation>(domain, o);
    applyRuleValues(*next, values);
    if (budget) setViewBudget(*next, &region);
    sim = std::move(next);
  });
  appearance_.reset();
  status("new particles: " + std::to_string(live_.budget));
}

void Viewer::pushViewBudget(const CameraView& view) {
  const Mat4f clip = view.clipFromWorld();
  if (budgetViewValid_ && clip == budgetView_) return;
  budgetView_ = clip;
  budgetViewValid_ = true;
  worker_->post([region = budgetRegion(view, box_.diagonal(), depth_)](
                    std::unique_ptr<Simulation>& sim) { setViewBudget(*sim, &region); });
}

void Viewer::setPaused(bool paused) {
  paused_ = paused;
  worker_->setPaused(paused_ || live_.lockStep);
}

void Viewer::singleStep(int steps) {
  if (!paused_) setPaused(true);
  worker_->requestSteps(steps);
}

void Viewer::requestScreenshot(const std::string& path) {
  screenshots_.push_back(path);
}

void Viewer::startRecording(const std::string& path) {
  if (recorder_) stopRecording();
  try {
    SinkOptions options;
    options.width = width_ > 0 ? width_ & ~1 : 0;
    options.height = height_ > 0 ? height_ & ~1 : 0;
    if (options.width == 0)
      window_->framebufferSize(options.width, options.height), options.width &= ~1,
          options.height &= ~1;
    options.frames = 1;
    options.fps = cli_.job.options.fps;
    if (sinkKindOf(path) != SinkKind::Mp4)
      throw InputError(path, "", "recordings are MP4: expected a .mp4 name");
    recorder_ = makeFrameSink(path, options);
    recordPath_ = path;
    recordWidth_ = options.width;
    recordHeight_ = options.height;
    recordedFrames_ = 0;
    status("recording " + path);
  } catch (const InputError& e) {
    recorder_.reset();
    status(e.what());
  }
}

void Viewer::stopRecording() {
  if (!recorder_) return;
  try {
    recorder_->finish();
    status("recorded " + std::to_string(recordedFrames_) + " frames to " + recordPath_);
  } catch (const std::exception& e) {
    status(std::string("recording failed: ") + e.what());
  }
  recorder_.reset();
}

void Viewer::savePreset(const std::string& path) {
  finishPtfEdits();  // the preset holds the PTF the simulation runs
  std::string ptf;   // an edited PTF goes in a file beside the preset
  if (ptfEdited_) {
    ptf = std::filesystem::absolute(std::filesystem::path(path).replace_extension(".ptf")).string();
    try {
      writeFileAtomic(ptf, static_cast<const VolumeDomain&>(*input_.domain).ptf().toText());
    } catch (const InputError& e) {
      status(e.what());
      return;
    }
  }
  PresetWriter w;
  w.value("input", cli_.job.options.input);
  w.table("simulation");
  if (!ptf.empty()) w.value("ptf", ptf);
  w.value("particles", (long long)live_.budget);
  w.value("seed", (long long)live_.seed);
  w.value("speed", live_.speed);
  w.value("lifetime", live_.lifetime);
  w.value("flock-radius", live_.flockRadius);
  w.value("repel-radius", live_.repelRadius);
  w.table("rules");
  std::vector<std::string> enabled;
  for (const auto& r : live_.rules)
    if (r->enabled) enabled.push_back(r->name());
  w.value("enabled", enabled);
  for (const auto& r : live_.rules) {
    w.table("rules." + r->name());
    for (const RuleParam& p : r->params()) w.value(p.name, *p.value);
  }
  const Camera& c = camera_->camera();
  w.table("camera");
  const Vec3f eye = c.eye();
  w.value("eye", std::vector<float>{eye.x(), eye.y(), eye.z()});
  w.value("target", std::vector<float>{c.target.x(), c.target.y(), c.target.z()});
  w.value("up", std::vector<float>{c.up.x(), c.up.y(), c.up.z()});
  w.value("fov", c.fovyDeg);
  w.table("appearance");
  w.value("color", colorModesText(live_.style.colorModes));
  w.value("particle-color", colorText(live_.style.color));
  w.value("color-smoothing", live_.style.colorBlend);
  w.value("shape", particleShapeName(live_.style.shape));
  w.value("particle-size", live_.style.sizePixels);
  w.value("background", colorText(live_.scene.background));
  w.value("surface-color", colorText(live_.scene.surface.color));
  w.value("gooch", live_.scene.surface.gooch);
  w.value("surface-texture", live_.surfaceTexture);
  w.table("render");
  w.value("size", std::to_string(width_) + "x" + std::to_string(height_));
  w.value("steps-per-frame", (long long)live_.stepsPerFrame);
  std::string tf = live_.tf;
  if (tfEdited_) {  // the edited TF goes in a file beside the preset
    tf = std::filesystem::absolute(std::filesystem::path(path).replace_extension(".tf")).string();
    try {
      writeFileAtomic(tf, TransferFunction(tfPoints_).toText());
    } catch (const InputError& e) {
      status(e.what());
      return;
    }
  }
  if (!tf.empty()) w.value("tf", tf);
  w.value("volume-step", live_.scene.volume.stepVoxels);
  w.value("volume-opacity", live_.scene.volume.opacityScale);
  w.value("view-budget", live_.viewBudget ? "on" : "off");
  // Every other option the viewer was given, as it was given.
  bool header = false;
  for (const CLI::Option* opt : command_.get_options()) {
    if (!opt->get_configurable() || opt->count() == 0 || opt->get_lnames().empty()) continue;
    const std::string name = opt->get_lnames().front();
    if (std::find(kLiveKeys.begin(), kLiveKeys.end(), name) != kLiveKeys.end()) continue;
    if (ptfEdited_ && (name == "iso" || name == "ptf")) continue;  // written above
    if (!header) w.table("options"), header = true;
    const std::vector<std::string>& results = opt->results();
    if (results.size() == 1)
      w.value(name, results[0]);
    else
      w.value(name, results);
  }
  try {
    writeFileAtomic(path, w.text());
    status("preset saved: " + path);
  } catch (const InputError& e) {
    status(e.what());
  }
}

void Viewer::loadPreset(const std::string& path) {
  // The preset's values through the library's setter, as `kinvis view --preset FILE` would give
  // them (keys of other commands, e.g. `steps` of `simulate`, are skipped).
  ViewCli next;
  try {
    next.job.options = presetOptions(path, command_);
  } catch (const InputError& e) {
    status(commandLineMessage(e));
    return;
  }
  next.job.preset = path;
  // Outputs and unattended settings stay as this run was started.
  const JobOptions& now = cli_.job.options;
  JobOptions& options = next.job.options;
  next.screenshot = cli_.screenshot;
  next.script = cli_.script;
  options.metrics = now.metrics;
  next.record = cli_.record;
  options.frames = now.frames;
  next.lockStep = cli_.lockStep;
  next.hidePanel = !showPanel_;
  const bool sameInput = !ptfEdited_ && options.input == now.input &&
                         options.levels.isovalues == now.levels.isovalues &&
                         options.levels.ptfFile == now.levels.ptfFile && options.levels.scale == now.levels.scale &&
                         options.raw.dims == now.raw.dims && options.raw.type == now.raw.type &&
                         options.raw.spacing == now.raw.spacing;
  try {
    openSession(next, sameInput);
    cli_ = next;
    status("preset loaded: " + path);
  } catch (const InputError& e) {
    status(commandLineMessage(e));
    if (!worker_) openSession(cli_, false);  // back to what was running
  }
}

void Viewer::runAction(const ScriptAction& a) {
  const auto on = [&](size_t k) { return a.args[k] == "on"; };
  if (a.verb == "set") {
    const size_t dot = a.args[0].find('.');
    Rule* rule = findRule(live_.rules, a.args[0].substr(0, dot));
    for (const RuleParam& p : rule->params())
      if (p.name == a.args[0].substr(dot + 1)) *p.value = float(a.numbers[0]);
    pushRules();
  } else if (a.verb == "rule") {
    findRule(live_.rules, a.args[0])->enabled = on(1);
    pushRules();
  } else if (a.verb == "speed") {
    live_.speed = float(a.numbers[0]);
    pushSpeed();
  } else if (a.verb == "lifetime") {
    live_.lifetime = float(a.numbers[0]);
    pushLifetime();
  } else if (a.verb == "budget") {
    live_.budget = size_t(a.numbers[0]);
    rebuildSimulation();
  } else if (a.verb == "view-budget") {
    live_.viewBudget = on(0);
  } else if (a.verb == "orbit") {
    camera_->orbitDegrees(float(a.numbers[0]), float(a.numbers[1]));
  } else if (a.verb == "zoom") {
    camera_->zoom(float(a.numbers[0]));
  } else if (a.verb == "pan") {
    // Fractions of the view height.
    camera_->pan(float(a.numbers[0]) * float(height_), float(a.numbers[1]) * float(height_),
                 height_);
  } else if (a.verb == "view") {
    camera_->standardView(a.args[0]);
  } else if (a.verb == "reset") {
    camera_->reset(height_ > 0 ? float(width_) / float(height_) : 1.0f);
  } else if (a.verb == "pause") {
    setPaused(true);
  } else if (a.verb == "resume") {
    setPaused(false);
  } else if (a.verb == "step") {
    singleStep(int(a.numbers[0]));
  } else if (a.verb == "panel") {
    showPanel_ = on(0);
  } else if (a.verb == "texture") {
    setSurfaceTexture(a.args[0]);
  } else if (a.verb == "shape") {
    live_.style.shape = live_.scene.shape = parseParticleShape(a.args[0], "shape");
    appearance_.setStyle(live_.style);
    styleChanged_ = true;
  } else if (a.verb == "color") {
    live_.style.colorModes = parseColorModes(a.args[0], "color");
    appearance_.setStyle(live_.style);
    styleChanged_ = true;
  } else if (a.verb == "particle-size") {
    live_.style.sizePixels = float(a.numbers[0]);
    appearance_.setStyle(live_.style);
    styleChanged_ = true;
  } else if (a.verb == "screenshot") {
    requestScreenshot(a.args[0]);
  } else if (a.verb == "record") {
    startRecording(a.args[0]);
  } else if (a.verb == "stop-record") {
    stopRecording();
  } else if (a.verb == "save-preset") {
    savePreset(a.args[0]);
  } else if (a.verb == "load-preset") {
    loadPreset(a.args[0]);
  } else if (a.verb == "tf-point") {
    if (!input_.volume) {
      status("tf-point: the input is not a volume");
      return;
    }
    prepareTfEditor();
    const auto [lo, hi] = input_.volume->valueRange();
    addTfPoint(lo + std::clamp(a.numbers[0], 0.0, 1.0) * (double(hi) - double(lo)),
               float(a.numbers[1]));
  } else if (a.verb == "ptf") {
    setPtf(a.args[0], a.numbers);
  } else if (a.verb == "quit") {
    quit_ = true;
  }
}

}  // namespace kinvis::app
