#include "kinvis/look/particle_style.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace {
std::vector<std::string> splitAny(const std::string& text, const std::string& separators) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : text) {
    if (separators.find(c) != std::string::npos) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}
}  // namespace

ParticleShape parseParticleShape(const std::string& text, const std::string& option) {
  static const std::map<std::string, ParticleShape> names{
      {"point", ParticleShape::Point},     {"perspective", ParticleShape::Perspective},
      {"density", ParticleShape::Density}, {"disc", ParticleShape::Disc},
      {"disk", ParticleShape::Disc},       {"stroke", ParticleShape::Stroke}};
  auto it = names.find(text);
  if (it == names.end())
    throw ParameterError(option, "", "unknown shape '" + text +
                                     "'; expected point, perspective, density, disc or stroke");
  return it->second;
}

std::string particleShapeName(ParticleShape shape) {
  switch (shape) {
    case ParticleShape::Point: return "point";
    case ParticleShape::Perspective: return "perspective";
    case ParticleShape::Density: return "density";
    case ParticleShape::Disc: return "disc";
    case ParticleShape::Stroke: return "stroke";
  }
  return "point";
}

namespace {
// The colour modes by name, in the order colorModesName writes them ("gooch": lighting too).
const std::vector<std::pair<std::string, uint32_t>>& colorModeNames() {
  static const std::vector<std::pair<std::string, uint32_t>> names{
      {"constant", kColorConstant}, {"lighting", kColorLighting}, {"direction", kColorDirection},
      {"curvature", kColorCurvature}, {"gradient", kColorGradient}, {"view", kColorView},
      {"gooch", kColorLighting}};
  return names;
}
}  // namespace

uint32_t parseColorModes(const std::string& text, const std::string& option) {
  uint32_t modes = 0;
  for (const std::string& part : splitAny(text, "+,")) {
    const auto& names = colorModeNames();
    auto it = std::find_if(names.begin(), names.end(), [&](const auto& n) { return n.first == part; });
    if (it == names.end())
      throw ParameterError(option, "", "unknown colour mode '" + part +
                                       "'; expected constant, lighting, direction, curvature, "
                                       "gradient or view, combined with '+'");
    modes |= it->second;
  }
  return modes;
}

std::string colorModesName(uint32_t modes) {
  std::string out;
  for (const auto& [name, bit] : colorModeNames())
    if (bit != kColorConstant && (modes & bit)) {  // "gooch" finds its bit cleared by "lighting"
      out += (out.empty() ? "" : "+") + name;
      modes &= ~bit;
    }
  return out.empty() ? "constant" : out;
}

void checkColorModes(uint32_t modes, bool isSurface, const std::string& option) {
  if ((modes & kColorGradient) && isSurface)
    throw ParameterError(option, "",
                     "'gradient' colours by a volume's gradient magnitude and a mesh has "
                     "none; use curvature (|k1|) on meshes");
}

Vec3f parseColor(const std::string& text, const std::string& option) {
  static const std::map<std::string, Vec3f> names{
      {"orange", {1.0f, 0.52f, 0.08f}}, {"white", {1, 1, 1}},          {"black", {0, 0, 0}},
      {"red", {0.9f, 0.1f, 0.1f}},      {"green", {0.1f, 0.8f, 0.2f}}, {"blue", {0.15f, 0.35f, 1.0f}},
      {"yellow", {1.0f, 0.9f, 0.1f}},   {"grey", {0.5f, 0.5f, 0.5f}},  {"gray", {0.5f, 0.5f, 0.5f}},
      {"cyan", {0.1f, 0.85f, 0.9f}},    {"magenta", {0.9f, 0.2f, 0.8f}}};
  const std::string expected = "expected #rrggbb, R,G,B in [0,1] or a colour name";
  if (auto it = names.find(text); it != names.end()) return it->second;
  if (text.size() == 7 && text[0] == '#') {
    char* end = nullptr;
    const unsigned long v = std::strtoul(text.c_str() + 1, &end, 16);
    if (*end != '\0') throw ParameterError(option, "", "bad colour '" + text + "'; " + expected);
    return Vec3f(float((v >> 16) & 255), float((v >> 8) & 255), float(v & 255)) / 255.0f;
  }
  const auto parts = splitAny(text, ",");
  if (parts.size() == 3) {
    Vec3f c;
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      c[k] = std::strtof(parts[k].c_str(), &end);
      if (parts[k].empty() || *end != '\0' || !(c[k] >= 0.0f && c[k] <= 1.0f))
        throw ParameterError(option, "", "bad colour '" + text + "'; " + expected);
    }
    return c;
  }
  throw ParameterError(option, "", "bad colour '" + text + "'; " + expected);
}

}  // namespace kinvis
