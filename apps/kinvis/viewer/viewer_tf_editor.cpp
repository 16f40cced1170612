// The volume rendering TF editor of the panel: control points over the histogram of the volume's
// values (control_point_editor.hpp: drag a point, right = scalar, up = opacity; double-click adds
// one; the selected point's colour below). Edits apply at once; a saved preset writes the TF next
// to it. The histogram is shared with the PTF editor (viewer_ptf_editor.cpp).
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "viewer/viewer_app.hpp"

namespace kinvis::app {

void Viewer::resetTfEditor() {
  tfEditValid_ = false;
  tfEdited_ = false;
  tfEditor_.reset();
}

void Viewer::prepareHistogram() {
  if (!histogram_.empty()) return;
  // Once per volume: the editors draw every frame, and a scan's range is a pass over its samples.
  valueRange_ = input_.volume->valueRange();
  histogram_ = valueHistogram(*input_.volume, 96);
}

void Viewer::prepareTfEditor() {
  prepareHistogram();
  const auto [lo, hi] = valueRange_;
  if (!tfEditValid_) {
    TransferFunction tf = renderingTf(live_.tf, input_);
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
  const auto [lo, hi] = valueRange_;
  std::vector<ControlPoint> points;
  for (const TransferFunction::Point& p : tfPoints_) {
    const Vec4f& c = p.rgba;
    points.push_back({p.scalar, p.rgba.w(),
                      IM_COL32(int(255 * c.x()), int(255 * c.y()), int(255 * c.z()), 255)});
  }
  static const ControlPointLook look{"rendering TF over the histogram",
                                     IM_COL32(255, 255, 255, 200), 0, 0, 2};
  const ControlPointEdit edit = tfEditor_.draw("tf", points, histogram_, lo, hi, look);
  bool changed = edit.changed;
  if (edit.added >= 0) {  // a new point takes the colour the TF had there
    const double s = points[size_t(edit.added)].scalar;
    tfPoints_.insert(tfPoints_.begin() + edit.added,
                     TransferFunction::Point{s, TransferFunction(tfPoints_).at(s)});
  } else if (edit.removed >= 0) {
    tfPoints_.erase(tfPoints_.begin() + edit.removed);
  }
  for (size_t k = 0; k < points.size() && k < tfPoints_.size(); ++k) {
    tfPoints_[k].scalar = points[k].scalar;
    tfPoints_[k].rgba.w() = points[k].height;
  }
  if (const int k = tfEditor_.selected(); k >= 0 && k < int(tfPoints_.size()))
    changed |= ImGui::ColorEdit3("point colour", tfPoints_[size_t(k)].rgba.data());
  if (changed) {
    scene_->setTransferFunction(TransferFunction(tfPoints_));
    tfEdited_ = true;
  }
}

}  // namespace kinvis::app
