#include "kinvis/study/scoring.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "kinvis/core/error.hpp"

namespace kinvis {

std::string ScoringRule::text() const {
  if (kind == Kind::Basin) return "basin";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%s=%g", kind == Kind::Radius ? "radius" : "sigma", value);
  return buffer;
}

ScoringRule parseScoringRule(const std::string& text, const std::string& option) {
  const std::string expected = "expected basin, radius=R (world units) or sigma=K (bump widths)";
  ScoringRule rule;
  if (text == "basin") return rule;
  const size_t eq = text.find('=');
  const std::string key = text.substr(0, eq);
  if (eq == std::string::npos || (key != "radius" && key != "sigma"))
    throw InputError(option, "", "'" + text + "': " + expected);
  const std::string number = text.substr(eq + 1);
  char* end = nullptr;
  rule.value = std::strtod(number.c_str(), &end);
  if (number.empty() || *end != '\0' || !(rule.value > 0) || !std::isfinite(rule.value))
    throw InputError(option, "", "'" + text + "': the value must be a number > 0; " + expected);
  rule.kind = key == "radius" ? ScoringRule::Kind::Radius : ScoringRule::Kind::Sigma;
  return rule;
}

bool isCorrectClick(const StudyDataset& d, StudyTask task, const GroundPoint& g,
                    const ScoringRule& rule) {
  if (!std::isfinite(g.x) || !std::isfinite(g.y)) return false;
  const SurfaceExtremum& target = task == StudyTask::Max ? d.max : d.min;
  const int targetBump = task == StudyTask::Max ? d.info.tallestPeak() : d.info.deepestValley();
  const double toTarget = std::hypot(g.x - target.at.x, g.y - target.at.y);
  switch (rule.kind) {
    case ScoringRule::Kind::Radius:
      return toTarget <= rule.value;
    case ScoringRule::Kind::Sigma:
      return toTarget <= rule.value * d.info.bumps[size_t(targetBump)].sigma;
    case ScoringRule::Kind::Basin:
      break;
  }
  // Basin: the nearest of all peaks and valleys (the true extremum stands for its own bump).
  for (size_t k = 0; k < d.info.bumps.size(); ++k) {
    if (int(k) == targetBump) continue;
    const Vec2f& c = d.info.bumps[k].center;
    if (std::hypot(g.x - c.x(), g.y - c.y()) <= toTarget) return false;
  }
  return true;
}

}  // namespace kinvis
