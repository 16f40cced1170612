// The viewer's panel (Dear ImGui): live numbers, every rule with its parameters (generic, from
// Rule::params()), the budget, speed and lifetime, appearance, camera, outputs and the keys.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <iterator>

#include "kinvis/api/option_schema.hpp"
#include "viewer/viewer_app.hpp"

namespace kinvis::app {

namespace {
// The particle shapes in the schema's order (ParticleShape's order too).
const std::vector<const char*> kShapes = [] {
  std::vector<const char*> names;
  for (const std::string& s : optionSpec("shape").choices) names.push_back(s.c_str());
  return names;
}();
const char* const kTfPresets[] = {"grey", "bone", "tissue", "hot", "orbital"};

void tooltip(const std::string& text) {
  if (!text.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text.c_str());
}

// Slider ends of an option, from the option schema (kinvis/api/option_schema.hpp).
float lo(const char* option) { return float(sliderRange(optionSpec(option)).first); }
float hi(const char* option) { return float(sliderRange(optionSpec(option)).second); }
}  // namespace

void Viewer::drawPanel() {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(340, float(std::max(height_ - 16, 200))), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("kinvis view");

  // Live numbers.
  ImGui::Text("%.1f frames/s   %.1f steps/s", framesPerSecond_, stepsPerSecond_);
  ImGui::Text("%zu particles   step %llu   %.0f%% in view",
              front_ ? front_->particles.size() : size_t(0),
              (unsigned long long)(front_ ? front_->step : 0), 100.0 * inView_);
  if (ImGui::Button(paused_ ? "Run (space)" : "Pause (space)")) setPaused(!paused_);
  ImGui::SameLine();
  if (ImGui::Button("Step (n)")) singleStep(1);
  if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());

  if (ImGui::CollapsingHeader("Simulation", ImGuiTreeNodeFlags_DefaultOpen)) {
    int budget = int(live_.budget);
    if (ImGui::InputInt("budget", &budget, 1000, 10000, ImGuiInputTextFlags_EnterReturnsTrue) &&
        budget >= 1) {
      live_.budget = size_t(budget);
      rebuildSimulation();
    }
    tooltip("particles (Enter applies: new particles are placed)");
    const float diag = std::max(box_.diagonal(), 1e-6f);
    if (ImGui::SliderFloat("speed", &live_.speed, 1e-5f * diag, 0.05f * diag, "%.5f",
                           ImGuiSliderFlags_Logarithmic))
      pushSpeed();
    tooltip("world units per step");
    if (ImGui::SliderFloat("lifetime", &live_.lifetime, lo("lifetime"), hi("lifetime"), "%.0f steps")) pushLifetime();
    tooltip("mean particle lifetime in steps; 0 = forever");
    ImGui::SliderFloat("flock radius", &live_.flockRadius, lo("flock_radius"), hi("flock_radius"), "%.2f");
    if (ImGui::IsItemDeactivatedAfterEdit()) rebuildSimulation();
    tooltip("flocking and density radius, in mean spacings (applies on release: new particles)");
    ImGui::SliderFloat("repel radius", &live_.repelRadius, lo("repel_radius"), hi("repel_radius"), "%.2f");
    if (ImGui::IsItemDeactivatedAfterEdit()) rebuildSimulation();
    tooltip("repulsion radius, in mean spacings (applies on release: new particles)");
    ImGui::Checkbox("zoom-aware budget (b)", &live_.viewBudget);
    tooltip("Sec. VIII: particles outside the view are removed first and reborn inside it");
    if (ImGui::Checkbox("lock step", &live_.lockStep)) setPaused(paused_);
    tooltip("exactly 'steps/frame' steps per frame instead of free running");
    if (live_.lockStep) ImGui::SliderInt("steps/frame", &live_.stepsPerFrame, int(lo("steps_per_frame")), int(hi("steps_per_frame")));
  }

  if (ImGui::CollapsingHeader("Rules", ImGuiTreeNodeFlags_DefaultOpen)) {
    for (auto& rule : live_.rules) {
      ImGui::PushID(rule->name().c_str());
      if (ImGui::Checkbox(rule->name().c_str(), &rule->enabled)) pushRules();
      ImGui::Indent();
      for (const RuleParam& p : rule->params()) {
        if (ImGui::SliderFloat(p.name.c_str(), p.value, p.min, p.max, "%.4g")) pushRules();
        tooltip(p.description);
      }
      ImGui::Unindent();
      ImGui::PopID();
    }
  }

  if (ImGui::CollapsingHeader("Appearance", input_.volume ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
    bool changed = false;
    ImGui::TextUnformatted("colour modes (combined)");
    int modes = int(live_.style.colorModes);
    changed |= ImGui::CheckboxFlags("lighting", &modes, kColorLighting);
    ImGui::SameLine();
    changed |= ImGui::CheckboxFlags("direction", &modes, kColorDirection);
    changed |= ImGui::CheckboxFlags("curvature", &modes, kColorCurvature);
    ImGui::SameLine();
    changed |= ImGui::CheckboxFlags("gradient", &modes, kColorGradient);
    live_.style.colorModes = uint32_t(modes);
    changed |= ImGui::ColorEdit3("particle colour", live_.style.color.data());
    changed |= ImGui::SliderFloat("colour smoothing", &live_.style.colorBlend, lo("color_smoothing"), hi("color_smoothing"), "%.2f");
    int shape = int(live_.style.shape);
    if (ImGui::Combo("shape", &shape, kShapes.data(), int(kShapes.size()))) {
      live_.style.shape = live_.scene.shape = ParticleShape(shape);
      appearance_.reset();
      changed = true;
    }
    changed |= ImGui::SliderFloat("size", &live_.style.sizePixels, lo("particle_size"), hi("particle_size"), "%.1f px");
    if (changed) {
      appearance_.setStyle(live_.style);
      styleChanged_ = true;
    }
    ImGui::ColorEdit3("surface", live_.scene.surface.color.data());
    ImGui::Checkbox("Gooch surface", &live_.scene.surface.gooch);
    if (!input_.volume && ImGui::BeginCombo("surface texture", live_.surfaceTexture.c_str())) {
      for (const std::string& name : surfaceTextureChoices())  // Sec. VIII, Fig. 17
        if (ImGui::Selectable(name.c_str(), live_.surfaceTexture == name) && name != live_.surfaceTexture) {
          status("computing the " + name + " texture...");
          setSurfaceTexture(name);
        }
      ImGui::EndCombo();
    }
    ImGui::ColorEdit3("background", live_.scene.background.data());
    if (input_.volume) {
      const std::string preview = tfEdited_          ? "edited"
                                  : live_.tf.empty() ? "default for the input"
                                                     : live_.tf;
      if (ImGui::BeginCombo("volume TF", preview.c_str())) {
        for (const char* name : kTfPresets)
          if (ImGui::Selectable(name, live_.tf == name && !tfEdited_)) {
            live_.tf = name;
            scene_->setTransferFunction(TransferFunction::preset(live_.tf));
            resetTfEditor();
          }
        ImGui::EndCombo();
      }
      drawTfEditor();
      ImGui::SliderFloat("volume opacity", &live_.scene.volume.opacityScale, lo("volume_opacity"), hi("volume_opacity"), "%.2f");
      ImGui::SliderFloat("volume step", &live_.scene.volume.stepVoxels, lo("volume_step"), hi("volume_step"), "%.2f voxels");
    }
  }

  if (input_.volume &&
      ImGui::CollapsingHeader("Particle transfer function", ImGuiTreeNodeFlags_DefaultOpen)) {
    drawPtfEditor();
  }

  if (ImGui::CollapsingHeader("Camera")) {
    if (ImGui::Button("reset (r)"))
      camera_->reset(height_ > 0 ? float(width_) / float(height_) : 1.0f);
    int count = 0;
    const char* const* names = standardViewNames(count);
    for (int k = 0; k < count; ++k) {
      ImGui::SameLine();
      if (ImGui::Button(names[k])) camera_->standardView(names[k]);
      tooltip("key " + std::to_string(k + 1));
    }
  }

  if (ImGui::CollapsingHeader("Output", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::InputText("##shot", &shotPath_);
    ImGui::SameLine();
    if (ImGui::Button("screenshot (s)")) requestScreenshot(shotPath_);
    ImGui::InputText("##video", &videoPath_);
    ImGui::SameLine();
    if (ImGui::Button(recorder_ ? "stop (v)" : "record (v)"))
      recorder_ ? stopRecording() : startRecording(videoPath_);
    if (recorder_) ImGui::Text("recording: %ld frames", recordedFrames_);
    ImGui::InputText("##preset", &presetPath_);
    ImGui::SameLine();
    if (ImGui::Button("save")) savePreset(presetPath_);
    ImGui::SameLine();
    if (ImGui::Button("load")) loadPreset(presetPath_);
    tooltip("presets are TOML; `kinvis render --preset FILE -o OUT.mp4` renders the same");
  }

  if (ImGui::CollapsingHeader("Keys", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::TextUnformatted(
        "drag: orbit   right/middle/shift-drag: pan\n"
        "wheel: zoom   r: reset view   1-7: standard views\n"
        "space: pause  n: step   s: screenshot   v: record\n"
        "h: hide panel   b: zoom-aware budget   q/Esc: quit");
  }
  ImGui::End();
}

}  // namespace kinvis::app
