// The particle transfer function (PTF, Sec. IV-D, Fig. 9) editor of the panel, for volume inputs:
// which scalar values may hold particles, as control points over the histogram (the same widget
// as the rendering TF, control_point_editor.hpp, drawn in orange with a filled curve so the two
// are told apart), plus "peaks at" for narrow peaks like --iso. An edit applies without a
// restart: when the drag pauses (kPtfDebounceSeconds) or the point is let go, the domain is
// rebuilt on the PtfRebuilder thread over the same fields, then swapped into the simulation
// between two steps (Simulation::setDomain keeps the particles the new PTF admits).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <sstream>

#include "kinvis/core/error.hpp"
#include "viewer/viewer_app.hpp"

namespace kinvis::app {

namespace {
constexpr double kPtfDebounceSeconds = 0.3;  // a drag that rests this long applies
constexpr uint32_t kPtfFill = IM_COL32(255, 150, 40, 255);

const VolumeDomain* volumeDomain(const std::shared_ptr<const Domain>& domain) {
  return dynamic_cast<const VolumeDomain*>(domain.get());
}

}  // namespace

void Viewer::resetPtfEditor() {
  ptfPoints_.clear();
  ptfEditor_.reset();
  ptfPending_ = ptfApplyNow_ = false;
  if (const VolumeDomain* v = volumeDomain(input_.domain))
    for (size_t k = 0; k < v->ptf().scalars().size(); ++k)
      ptfPoints_.push_back({v->ptf().scalars()[k], float(v->ptf().weights()[k]), kPtfFill});
}

void Viewer::drawPtfEditor() {
  prepareHistogram();
  const auto [lo, hi] = valueRange_;
  static const ControlPointLook look{"PTF: which level sets hold particles",
                                     IM_COL32(255, 150, 40, 255), IM_COL32(70, 90, 140, 255),
                                     IM_COL32(255, 150, 40, 70), 2};
  const ControlPointEdit edit = ptfEditor_.draw("ptf", ptfPoints_, histogram_, lo, hi, look);
  if (edit.changed) {
    ptfPending_ = true;
    ptfChangedAt_ = clock_.seconds();
  }
  if (ptfPending_ && (edit.released || edit.added >= 0 || edit.removed >= 0)) ptfApplyNow_ = true;
  if (ImGui::InputText("peaks at", &ptfPeaksText_, ImGuiInputTextFlags_EnterReturnsTrue)) {
    try {
      setPtf("iso", parsePtfArgument("iso", ptfPeaksText_));
    } catch (const InputError& e) {
      status(e.what());
    }
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("isovalues V[,V2...], Enter applies: narrow peaks, as --iso");
  if (ptfBuilder_ && ptfBuilder_->busy()) ImGui::TextDisabled("rebuilding the particle domain...");
}

void Viewer::setPtf(const std::string& kind, const std::vector<double>& numbers) {
  if (!input_.volume) {
    status("ptf: the input is not a volume");
    return;
  }
  ParticleTransferFunction ptf;
  if (kind == "iso") {
    const auto [lo, hi] = input_.volume->valueRange();
    for (double v : numbers)
      if (!(v > lo && v < hi)) {
        status("ptf iso: " + std::to_string(v) + " is outside the value range (" +
               std::to_string(lo) + ", " + std::to_string(hi) + ")");
        return;
      }
    ptf =
        ParticleTransferFunction::narrow(numbers, 1e-4 * std::max(double(hi) - double(lo), 1e-30));
  } else {
    std::vector<double> scalars, weights;
    for (size_t k = 0; k + 1 < numbers.size(); k += 2)
      scalars.push_back(numbers[k]), weights.push_back(numbers[k + 1]);
    ptf = ParticleTransferFunction(std::move(scalars), std::move(weights));
  }
  ptfPoints_.clear();
  ptfEditor_.reset();
  for (size_t k = 0; k < ptf.scalars().size(); ++k)
    ptfPoints_.push_back({ptf.scalars()[k], float(ptf.weights()[k]), kPtfFill});
  ptfPending_ = ptfApplyNow_ = false;
  requestPtf(ptf);
}

void Viewer::requestPtf(const ParticleTransferFunction& ptf) {
  const VolumeDomain* base = volumeDomain(input_.domain);
  if (!base) return;
  if (ptf.empty()) {
    status("PTF not applied: expected a point with a weight > 0");
    return;
  }
  if (!ptfBuilder_) ptfBuilder_ = std::make_unique<PtfRebuilder>();
  ptfBuilder_->request(std::static_pointer_cast<const VolumeDomain>(input_.domain), ptf,
                       live_.budget, live_.seed, session_);
}

void Viewer::pollPtfRebuild(bool inFrame) {
  if (ptfPending_ && (ptfApplyNow_ || clock_.seconds() - ptfChangedAt_ >= kPtfDebounceSeconds)) {
    ptfPending_ = ptfApplyNow_ = false;
    requestPtf(ptfFromControlPoints(ptfPoints_));
  }
  if (!ptfBuilder_) return;
  if (inFrame && ptfBuilder_->busy())
    ++ptfRebuildFrames_;  // this frame is drawn while a build runs
  std::optional<BuiltPtf> built = ptfBuilder_->take();
  if (!built || built->session != session_) return;
  if (!built->domain) {
    status("PTF not applied: " + built->error);
    return;
  }
  ++ptfRebuilds_;
  ptfRebuildSeconds_ += built->seconds;
  input_.domain = built->domain;
  ptfEdited_ = true;
  auto sites = std::make_shared<std::vector<SpawnSite>>(std::move(built->sites));
  worker_->post([domain = built->domain, sites](std::unique_ptr<Simulation>& sim) {
    sim->setDomain(domain, std::move(*sites));
  });
  appearance_.reset();  // stroke tails of respawned particles would jump
  std::ostringstream line;
  line.precision(3);
  line << "PTF applied (" << built->domain->ptf().bands().size() << " band(s), rebuilt in "
       << built->seconds << " s)";
  status(line.str());
}

void Viewer::finishPtfEdits() {
  if (ptfPending_) ptfApplyNow_ = true;
  if (!ptfBuilder_ && !ptfPending_) return;
  pollPtfRebuild(false);  // sends a pending edit
  if (!ptfBuilder_) return;
  ptfBuilder_->waitIdle();
  pollPtfRebuild(false);  // applies it
  worker_->waitIdle();
}

}  // namespace kinvis::app
