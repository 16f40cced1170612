// The volume rendering TF editor of the panel: control points over the histogram of the volume's
// values (drag a point: right = scalar, up = opacity; double-click adds one; the selected point's
// colour below). Edits apply at once; a saved preset writes the TF next to it.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "viewer/viewer_app.hpp"

namespace kinvis::app {

void Viewer::resetTfEditor() {
  tfEditValid_ = false;
  tfEdited_ = false;
  tfSelected_ = -1;
}

void Viewer::prepareTfEditor() {
  const ScalarVolume& volume = *input_.volume;
  const auto [lo, hi] = volume.valueRange();
  const double range = hi > lo ? double(hi) - double(lo) : 1.0;
  if (histogram_.empty()) {  // log counts: the few voxels of the interesting material still show
    histogram_.assign(96, 0.0f);
    for (float v : volume.values) {
      const int bin = std::clamp(int((double(v) - lo) / range * double(histogram_.size())), 0,
                                 int(histogram_.size()) - 1);
      histogram_[size_t(bin)] += 1.0f;
    }
    float top = 0;
    for (float& c : histogram_) top = std::max(top, c = std::log1p(c));
    for (float& c : histogram_) c /= top > 0 ? top : 1.0f;
  }
  if (!tfEditValid_) {
    TransferFunction tf = renderingTf(live_.tf, cli_.sim.input);
    if (tf.relative()) tf = tf.resolve(lo, hi);
    tfPoints_ = tf.points();
    tfEditValid_ = true;
  }
}

int Viewer::addTfPoint(double scalar, float opacity) {
  TransferFunction::Point p{scalar, TransferFunction(tfPoints_).at(scalar)};
  p.rgba.w() = std::clamp(opacity, 0.0f, 1.0f);
  const auto at =
      std::upper_bound(tfPoints_.begin(), tfPoints_.end(), scalar,
                       [](double s, const TransferFunction::Point& q) { return s < q.scalar; });
  const int index = int(tfPoints_.insert(at, p) - tfPoints_.begin());
  scene_->setTransferFunction(TransferFunction(tfPoints_));
  tfEdited_ = true;
  return index;
}

void Viewer::drawTfEditor() {
  prepareTfEditor();
  const auto [lo, hi] = input_.volume->valueRange();
  const double range = hi > lo ? double(hi) - double(lo) : 1.0;

  ImGui::TextUnformatted("rendering TF over the histogram");
  const ImVec2 size(std::max(ImGui::GetContentRegionAvail().x, 100.0f), 90.0f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::PlotHistogram("##histogram", histogram_.data(), int(histogram_.size()), 0, nullptr, 0.0f,
                       1.0f, size);
  auto toScreen = [&](const TransferFunction::Point& p) {
    return ImVec2(origin.x + float((p.scalar - lo) / range) * size.x,
                  origin.y + (1.0f - std::clamp(p.rgba.w(), 0.0f, 1.0f)) * size.y);
  };
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (size_t k = 1; k < tfPoints_.size(); ++k)
    draw->AddLine(toScreen(tfPoints_[k - 1]), toScreen(tfPoints_[k]), IM_COL32(255, 255, 255, 200),
                  1.5f);
  for (size_t k = 0; k < tfPoints_.size(); ++k) {
    const Vec4f& c = tfPoints_[k].rgba;
    const ImU32 fill = IM_COL32(int(255 * c.x()), int(255 * c.y()), int(255 * c.z()), 255);
    draw->AddCircleFilled(toScreen(tfPoints_[k]), 5.0f, fill);
    draw->AddCircle(toScreen(tfPoints_[k]), 5.0f,
                    int(k) == tfSelected_ ? IM_COL32(255, 255, 0, 255) : IM_COL32(0, 0, 0, 255));
  }

  // Interaction over the plot.
  ImGui::SetCursorScreenPos(origin);
  ImGui::InvisibleButton("##tfarea", size);
  bool changed = false;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const double mouseScalar = lo + std::clamp((mouse.x - origin.x) / size.x, 0.0f, 1.0f) * range;
  const float mouseOpacity = std::clamp(1.0f - (mouse.y - origin.y) / size.y, 0.0f, 1.0f);
  if (ImGui::IsItemActivated()) {
    tfSelected_ = -1;
    float best = 8.0f;  // pixels
    for (size_t k = 0; k < tfPoints_.size(); ++k) {
      const ImVec2 s = toScreen(tfPoints_[k]);
      const float d = std::hypot(s.x - mouse.x, s.y - mouse.y);
      if (d < best) best = d, tfSelected_ = int(k);
    }
  }
  if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(0)) {
    tfSelected_ = addTfPoint(mouseScalar, mouseOpacity);
  } else if (ImGui::IsItemActive() && tfSelected_ >= 0 && ImGui::IsMouseDragging(0, 1.0f)) {
    // Scalars stay in order: a point moves between its neighbours.
    const size_t k = size_t(tfSelected_);
    const double left = k > 0 ? tfPoints_[k - 1].scalar : double(lo);
    const double right = k + 1 < tfPoints_.size() ? tfPoints_[k + 1].scalar : double(hi);
    tfPoints_[k].scalar = std::clamp(mouseScalar, left, right);
    tfPoints_[k].rgba.w() = mouseOpacity;
    changed = true;
  }
  if (tfSelected_ >= 0 && tfSelected_ < int(tfPoints_.size())) {
    TransferFunction::Point& p = tfPoints_[size_t(tfSelected_)];
    ImGui::Text("point %d: scalar %.4g, opacity %.3f", tfSelected_, p.scalar, p.rgba.w());
    changed |= ImGui::ColorEdit3("point colour", p.rgba.data());
    if (tfPoints_.size() > 2 && ImGui::Button("remove point")) {
      tfPoints_.erase(tfPoints_.begin() + tfSelected_);
      tfSelected_ = -1;
      changed = true;
    }
  } else {
    ImGui::TextDisabled("drag a point; double-click adds one");
  }
  if (changed) {
    scene_->setTransferFunction(TransferFunction(tfPoints_));
    tfEdited_ = true;
  }
}

}  // namespace kinvis::app
