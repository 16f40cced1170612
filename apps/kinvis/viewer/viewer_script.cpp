#include "viewer/viewer_script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/look/particle_style.hpp"
#include "kinvis/particles/rule.hpp"
#include "kinvis/api/job_options.hpp"
#include "viewer/camera_control.hpp"

namespace kinvis::app {

namespace {

// Argument kinds: n = number, w = word, o = on|off, f = file path.
const std::map<std::string, std::string>& signatures() {
  static const std::map<std::string, std::string> s{
      {"set", "wn"},       {"rule", "wo"},         {"speed", "n"},       {"lifetime", "n"},
      {"budget", "n"},     {"view-budget", "o"},   {"orbit", "nn"},      {"zoom", "n"},
      {"pan", "nn"},       {"view", "w"},          {"reset", ""},        {"pause", ""},
      {"resume", ""},      {"step", "n"},          {"panel", "o"},       {"shape", "w"},
      {"color", "w"},      {"particle-size", "n"}, {"screenshot", "f"},  {"record", "f"},
      {"stop-record", ""}, {"tf-point", "nn"},     {"save-preset", "f"}, {"load-preset", "f"},
      {"ptf", "ww"},       {"texture", "w"},    {"quit", ""}};
  return s;
}

bool parseNumber(const std::string& text, double& out) {
  std::istringstream in(text);
  in >> out;
  return in && in.peek() == EOF && std::isfinite(out);
}

void checkRuleParam(const std::string& path, const std::string& where, const std::string& target,
                    double value) {
  const size_t dot = target.find('.');
  const std::unique_ptr<Rule> rule =
      dot == std::string::npos ? nullptr : makeRule(target.substr(0, dot));
  if (!rule)
    throw InputError(path, where, "set: expected RULE.PARAM (e.g. flock.k), got '" + target + "'");
  const std::string param = target.substr(dot + 1);
  for (const RuleParam& p : rule->params())
    if (p.name == param) {
      if (value < p.min || value > p.max)
        throw InputError(path, where,
                         "set " + target + ": " + std::to_string(value) + " is outside [" +
                             std::to_string(p.min) + ", " + std::to_string(p.max) + "]");
      return;
    }
  throw InputError(path, where,
                   "set: rule '" + rule->name() + "' has no parameter '" + param + "'");
}

void checkAction(const std::string& path, const std::string& where, ScriptAction& a) {
  const auto& sig = signatures();
  const auto it = sig.find(a.verb);
  if (it == sig.end()) {
    std::string known;
    for (const auto& [name, _] : sig) known += (known.empty() ? "" : ", ") + name;
    throw InputError(path, where, "unknown action '" + a.verb + "'; expected one of " + known);
  }
  const std::string& kinds = it->second;
  if (a.args.size() != kinds.size())
    throw InputError(path, where,
                     a.verb + ": expected " + std::to_string(kinds.size()) + " argument(s), got " +
                         std::to_string(a.args.size()));
  for (size_t k = 0; k < kinds.size(); ++k) {
    const std::string& arg = a.args[k];
    if (kinds[k] == 'n') {
      double v = 0;
      if (!parseNumber(arg, v))
        throw InputError(path, where, a.verb + ": '" + arg + "' is not a number");
      a.numbers.push_back(v);
    } else if (kinds[k] == 'o' && arg != "on" && arg != "off") {
      throw InputError(path, where, a.verb + ": expected on or off, got '" + arg + "'");
    }
  }
  auto positive = [&](double v, const char* what) {
    if (!(v > 0)) throw InputError(path, where, a.verb + ": " + what + " must be > 0");
  };
  if (a.verb == "set") checkRuleParam(path, where, a.args[0], a.numbers[0]);
  if (a.verb == "rule" && !makeRule(a.args[0]))
    throw InputError(path, where, "rule: unknown rule '" + a.args[0] + "'");
  if (a.verb == "zoom") positive(a.numbers[0], "the factor");
  if (a.verb == "tf-point" &&
      !(a.numbers[0] >= 0 && a.numbers[0] <= 1 && a.numbers[1] >= 0 && a.numbers[1] <= 1))
    throw InputError(path, where, "tf-point: expected FRACTION OPACITY, both in [0, 1]");
  if (a.verb == "ptf") {
    try {
      a.numbers = parsePtfArgument(a.args[0], a.args[1]);
    } catch (const InputError& e) {
      throw InputError(path, where, e.what());
    }
  }
  if (a.verb == "speed" && !(a.numbers[0] >= 0))
    throw InputError(path, where, "speed: must be >= 0");
  if (a.verb == "lifetime" && !(a.numbers[0] >= 0))
    throw InputError(path, where, "lifetime: must be >= 0");
  if (a.verb == "budget" &&
      !(a.numbers[0] >= 1 && a.numbers[0] <= 1e8 && std::floor(a.numbers[0]) == a.numbers[0]))
    throw InputError(path, where, "budget: expected a whole number of particles in 1..100000000");
  if (a.verb == "step" && !(a.numbers[0] >= 1 && std::floor(a.numbers[0]) == a.numbers[0]))
    throw InputError(path, where, "step: expected a whole number of steps >= 1");
  if (a.verb == "particle-size" && !(a.numbers[0] >= 0.5 && a.numbers[0] <= 200))
    throw InputError(path, where, "particle-size: expected 0.5..200 pixels");
  if (a.verb == "shape") (void)parseParticleShape(a.args[0], path + ":" + where + ": shape");
  if (a.verb == "color") (void)parseColorModes(a.args[0], path + ":" + where + ": color");
  if (a.verb == "texture" &&
      std::find(surfaceTextureChoices().begin(), surfaceTextureChoices().end(), a.args[0]) == surfaceTextureChoices().end())
    throw InputError(path, where, "texture: expected none, lic:pcd1, lic:pcd2, hatch:pcd1 or hatch:pcd2");
  if (a.verb == "screenshot" || a.verb == "record" || a.verb == "save-preset") {
    try {
      AtomicFile probe(a.args[0]);  // the directory exists and is writable
    } catch (const InputError& e) {
      throw InputError(path, where, a.verb + ": " + e.what());
    }
  }
  if (a.verb == "record" &&
      (a.args[0].size() < 4 || a.args[0].substr(a.args[0].size() - 4) != ".mp4"))
    throw InputError(path, where, "record: expected a file name ending in .mp4");
  if (a.verb == "view") {
    CameraControl probe(Box3{}, "", 1.0f, ViewConvention::Anatomical);  // knows every name
    if (!probe.standardView(a.args[0]))
      throw InputError(path, where,
                       "view: expected front, back, left, right, top, bottom, iso, or on "
                       "oriented volumes anterior, posterior, superior, inferior");
  }
}

}  // namespace

std::vector<double> parsePtfArgument(const std::string& kind, const std::string& text) {
  std::vector<double> out;
  std::stringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    if (kind == "iso") {
      double v = 0;
      if (!parseNumber(item, v))
        throw InputError("ptf", "", "iso: expected isovalues V[,V2...], got '" + text + "'");
      out.push_back(v);
      continue;
    }
    const size_t colon = item.find(':');
    double s = 0, w = 0;
    if (colon == std::string::npos || !parseNumber(item.substr(0, colon), s) ||
        !parseNumber(item.substr(colon + 1), w))
      throw InputError("ptf", "", "points: expected SCALAR:WEIGHT,..., got '" + item + "'");
    if (!(w >= 0 && w <= 1))
      throw InputError("ptf", "", "points: weight " + item.substr(colon + 1) + " is outside [0, 1]");
    if (!out.empty() && s < out[out.size() - 2])
      throw InputError("ptf", "", "points: scalars must not decrease, got '" + text + "'");
    out.push_back(s), out.push_back(w);
  }
  if (kind != "iso" && kind != "points")
    throw InputError("ptf", "", "expected 'ptf iso V[,V2...]' or 'ptf points S:W,...', got '" + kind + "'");
  if (out.empty()) throw InputError("ptf", "", kind + ": expected at least one value");
  if (kind == "points") {
    bool positive = false;
    for (size_t k = 1; k < out.size(); k += 2) positive |= out[k] > 0;
    if (out.size() < 4 || !positive)
      throw InputError("ptf", "", "points: expected two or more points, one with a weight > 0");
  }
  return out;
}

std::vector<ScriptAction> readScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the script");
  std::vector<ScriptAction> actions;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    const size_t hash = text.find('#');
    if (hash != std::string::npos) text.resize(hash);
    std::istringstream words(text);
    std::string frame;
    if (!(words >> frame)) continue;  // blank or comment
    const std::string where = "line " + std::to_string(line);
    ScriptAction a;
    a.line = line;
    double f = 0;
    if (!parseNumber(frame, f) || f < 0 || std::floor(f) != f)
      throw InputError(
          path, where,
          "expected FRAME ACTION ARGS..., with FRAME a whole number >= 0; got '" + frame + "'");
    a.frame = long(f);
    if (!(words >> a.verb)) throw InputError(path, where, "frame " + frame + " has no action");
    for (std::string w; words >> w;) a.args.push_back(w);
    checkAction(path, where, a);
    actions.push_back(std::move(a));
  }
  std::stable_sort(actions.begin(), actions.end(),
                   [](const ScriptAction& x, const ScriptAction& y) { return x.frame < y.frame; });
  return actions;
}

}  // namespace kinvis::app
