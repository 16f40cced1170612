#include "viewer/control_point_editor.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace kinvis::app {

int insertControlPoint(std::vector<ControlPoint>& points, const ControlPoint& point) {
  const auto at = std::upper_bound(points.begin(), points.end(), point.scalar,
                                   [](double s, const ControlPoint& q) { return s < q.scalar; });
  return int(points.insert(at, point) - points.begin());
}

ControlPointEdit ControlPointEditor::draw(const char* id, std::vector<ControlPoint>& points,
                                          const std::vector<float>& histogram, double lo, double hi,
                                          const ControlPointLook& look) {
  ControlPointEdit edit;
  const double range = hi > lo ? hi - lo : 1.0;
  if (selected_ >= int(points.size())) selected_ = -1;
  ImGui::PushID(id);
  ImGui::TextUnformatted(look.title.c_str());
  const ImVec2 size(std::max(ImGui::GetContentRegionAvail().x, 100.0f), 90.0f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  if (look.histogram) ImGui::PushStyleColor(ImGuiCol_PlotHistogram, look.histogram);
  ImGui::PlotHistogram("##histogram", histogram.data(), int(histogram.size()), 0, nullptr, 0.0f,
                       1.0f, size);
  if (look.histogram) ImGui::PopStyleColor();
  auto toScreen = [&](const ControlPoint& p) {
    return ImVec2(origin.x + float((p.scalar - lo) / range) * size.x,
                  origin.y + (1.0f - std::clamp(p.height, 0.0f, 1.0f)) * size.y);
  };
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (size_t k = 1; k < points.size(); ++k) {
    const ImVec2 a = toScreen(points[k - 1]), b = toScreen(points[k]);
    if (look.area) {
      const float base = origin.y + size.y;
      draw->AddQuadFilled(a, b, ImVec2(b.x, base), ImVec2(a.x, base), look.area);
    }
    draw->AddLine(a, b, look.line, 1.5f);
  }
  for (size_t k = 0; k < points.size(); ++k) {
    draw->AddCircleFilled(toScreen(points[k]), 5.0f, points[k].fill);
    draw->AddCircle(toScreen(points[k]), 5.0f,
                    int(k) == selected_ ? IM_COL32(255, 255, 0, 255) : IM_COL32(0, 0, 0, 255));
  }

  // Interaction over the plot.
  ImGui::SetCursorScreenPos(origin);
  ImGui::InvisibleButton("##area", size);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const double mouseScalar = lo + std::clamp((mouse.x - origin.x) / size.x, 0.0f, 1.0f) * range;
  const float mouseHeight = std::clamp(1.0f - (mouse.y - origin.y) / size.y, 0.0f, 1.0f);
  if (ImGui::IsItemActivated()) {
    selected_ = -1;
    float best = 8.0f;  // pixels
    for (size_t k = 0; k < points.size(); ++k) {
      const ImVec2 s = toScreen(points[k]);
      const float d = std::hypot(s.x - mouse.x, s.y - mouse.y);
      if (d < best) best = d, selected_ = int(k);
    }
  }
  edit.released = ImGui::IsItemDeactivated() && selected_ >= 0;
  if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(0)) {
    const ControlPoint fill = points.empty() ? ControlPoint{} : points[0];
    selected_ = edit.added = insertControlPoint(points, {mouseScalar, mouseHeight, fill.fill});
    edit.changed = true;
  } else if (ImGui::IsItemActive() && selected_ >= 0 && ImGui::IsMouseDragging(0, 1.0f)) {
    // Scalars stay in order: a point moves between its neighbours.
    const size_t k = size_t(selected_);
    const double left = k > 0 ? points[k - 1].scalar : lo;
    const double right = k + 1 < points.size() ? points[k + 1].scalar : hi;
    const double scalar = std::clamp(mouseScalar, left, right);
    edit.dragging = true;
    if (scalar != points[k].scalar || mouseHeight != points[k].height) {
      points[k].scalar = scalar;
      points[k].height = mouseHeight;
      edit.changed = true;
    }
  }
  if (selected_ >= 0) {
    const ControlPoint& p = points[size_t(selected_)];
    ImGui::Text("point %d: scalar %.4g, height %.3f", selected_, p.scalar, p.height);
    if (points.size() > look.minPoints && ImGui::Button("remove point")) {
      points.erase(points.begin() + selected_);
      edit.removed = selected_;
      selected_ = -1;
      edit.changed = true;
    }
  } else {
    ImGui::TextDisabled("drag a point; double-click adds one");
  }
  ImGui::PopID();
  return edit;
}

std::vector<float> valueHistogram(const ScalarVolume& volume, int bins) {
  const auto [lo, hi] = volume.valueRange();
  const double range = hi > lo ? double(hi) - double(lo) : 1.0;
  std::vector<float> histogram(size_t(bins), 0.0f);
  for (float v : volume.values) {
    const int bin = std::clamp(int((double(v) - lo) / range * bins), 0, bins - 1);
    histogram[size_t(bin)] += 1.0f;
  }
  float top = 0;
  for (float& c : histogram) top = std::max(top, c = std::log1p(c));
  for (float& c : histogram) c /= top > 0 ? top : 1.0f;
  return histogram;
}

ParticleTransferFunction ptfFromControlPoints(const std::vector<ControlPoint>& points) {
  std::vector<double> scalars, weights;
  for (const ControlPoint& p : points)
    scalars.push_back(p.scalar), weights.push_back(std::clamp(double(p.height), 0.0, 1.0));
  return ParticleTransferFunction(std::move(scalars), std::move(weights));
}

}  // namespace kinvis::app
