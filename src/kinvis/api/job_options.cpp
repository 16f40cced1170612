#include "kinvis/api/job_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "kinvis/core/error.hpp"

namespace kinvis {
namespace {

std::vector<std::string> splitList(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

// The whole text as a finite number, or nullopt.
std::optional<double> numberOf(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

float parseFloat(const std::string& text, const std::string& parameter,
                 const std::string& expected) {
  const std::optional<double> v = numberOf(text);
  if (v && std::isfinite(float(*v))) return float(*v);
  throw ParameterError(parameter, "", "'" + text + "' is not a number; expected " + expected);
}

const OptionSpec& specOf(const std::string& name) {
  if (const OptionSpec* spec = findOptionSpec(name)) return *spec;
  throw ParameterError(name, "",
                       "unknown option; the options are those of docs/api.md \"Options\"");
}

void apply(JobOptions& options, const OptionSpec& spec, const std::string& text) {
  const std::string problem = optionValueProblem(spec, text);
  if (!problem.empty()) throw ParameterError(parameterName(spec), "", problem);
  double number = 0;
  if (spec.kind == OptionKind::Number || spec.kind == OptionKind::Integer) number = *numberOf(text);
  if (spec.kind == OptionKind::Flag) number = text == "true" || text == "1" ? 1 : 0;
  KINVIS_CHECK(spec.apply != nullptr, "option '" + spec.name + "' sets no field");
  spec.apply(options, text, number);
  if (!optionGiven(options, spec.name)) options.given.push_back(spec.name);
}

}  // namespace

std::string optionValueProblem(const OptionSpec& spec, const std::string& text) {
  switch (spec.kind) {
    case OptionKind::Number:
    case OptionKind::Integer: {
      const std::optional<double> v = numberOf(text);
      if (!v) return "'" + text + "' is not a number";
      try {
        checkOptionValue(spec, *v);
      } catch (const ParameterError& e) {
        return e.detail();
      }
      return "";
    }
    case OptionKind::Choice:
      try {
        checkOptionChoice(spec, text);
      } catch (const ParameterError& e) {
        return e.detail();
      }
      return "";
    case OptionKind::Flag:
      return text == "true" || text == "false" || text == "1" || text == "0"
                 ? ""
                 : "'" + text + "': expected true or false";
    case OptionKind::Text:
      return "";
  }
  return "";
}

void setOption(JobOptions& options, const std::string& name, const std::string& text) {
  apply(options, specOf(name), text);
}

void setOptionValues(JobOptions& options, const std::string& name,
                     const std::vector<std::string>& texts) {
  const OptionSpec& spec = specOf(name);
  if (spec.repeatable) {
    spec.clear(options);
  } else if (texts.size() != 1) {
    throw ParameterError(parameterName(spec), "",
                         "expected one value, got " + std::to_string(texts.size()));
  }
  for (const std::string& text : texts) apply(options, spec, text);
}

void setOptions(JobOptions& options, const std::vector<OptionText>& values) {
  for (const auto& [name, text] : values) setOption(options, name, text);
}

bool optionGiven(const JobOptions& options, const std::string& name) {
  return std::find(options.given.begin(), options.given.end(), name) != options.given.end();
}

BakeSettings bakeSettings(const JobOptions& options) {
  BakeSettings s = options.bake;
  s.fps = options.fps;
  s.camera = options.render.camera;
  s.texture = options.render.texture;
  if (optionGiven(options, "lifetime")) s.lifetime = options.simulation.options.lifetime;
  return s;
}

InputOptions inputOptions(const JobOptions& options) {
  InputOptions in;
  in.input = options.input;
  // Raw-volume options given for a mesh are a mistake worth one clear line, not silence.
  if (options.raw.dims.empty() && !isVolumeInput(options.input)) {
    const char* given = !options.raw.type.empty()      ? "type"
                        : !options.raw.spacing.empty() ? "spacing"
                                                       : nullptr;
    if (given)
      throw ParameterError(
          given, "", std::string("applies to volumes only, and '") + options.input + "' is a mesh");
  }
  in.raw = parseRawVolumeOptions(options.raw);
  in.levels = options.levels;
  return in;
}

std::string shellWord(const std::string& text) {
  bool plain = !text.empty();
  for (const char c : text)
    if (!std::isalnum(static_cast<unsigned char>(c)) &&
        std::string(",.:=_+-/#%@").find(c) == std::string::npos)
      plain = false;
  if (plain) return text;
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string commandLineWords(const std::vector<OptionText>& values) {
  std::string out;
  for (const auto& [name, text] : values) {
    const OptionSpec& spec = specOf(name);
    const std::string problem = optionValueProblem(spec, text);
    if (!problem.empty()) throw ParameterError(parameterName(spec), "", problem);
    const std::string spelling = commandLineSpelling(parameterName(spec));
    if (spec.kind == OptionKind::Flag) {
      if (text == "true" || text == "1") out += (out.empty() ? "" : " ") + spelling;
      continue;
    }
    out += (out.empty() ? "" : " ") + spelling + " " + shellWord(text);
  }
  return out;
}

void parseSize(const std::string& text, int& width, int& height) {
  const size_t x = text.find('x');
  char* end1 = nullptr;
  char* end2 = nullptr;
  if (x != std::string::npos) {
    const std::string w = text.substr(0, x), h = text.substr(x + 1);
    const long wide = std::strtol(w.c_str(), &end1, 10), high = std::strtol(h.c_str(), &end2, 10);
    const OptionSpec& spec = optionSpec("size");
    const auto inRange = [&](long v) { return v >= spec.min && v <= spec.max; };
    if (!w.empty() && !h.empty() && *end1 == '\0' && *end2 == '\0' && inRange(wide) && inRange(high)) {
      width = int(wide), height = int(high);
      return;
    }
  }
  throw ParameterError("size", "",
                       "'" + text + "' is not WxH with 8..8192 pixels each (e.g. 1024x768)");
}

std::vector<double> parseIsovalues(const std::string& text) {
  std::vector<double> isos;
  for (const std::string& v : splitList(text, ',')) {
    const std::optional<double> value = numberOf(v);
    if (!value || !std::isfinite(float(*value)))
      throw ParameterError("iso", "", "'" + v + "': expected isovalues or 'all' (V[,V2...])");
    isos.push_back(float(*value));  // single precision, as the samples are
  }
  if (!text.empty() && isos.empty())
    throw ParameterError("iso", "", "'" + text + "': expected isovalues V[,V2...]");
  return isos;
}

PreferSetup parsePrefer(const std::string& text) {
  const std::string expected = "X,Y,Z:K (world) or down:K (down the view), e.g. down:0.1";
  const auto colon = text.find(':');
  const std::string head = text.substr(0, colon);
  PreferSetup prefer;
  if (head != "down") {
    const auto xyz = splitList(head, ',');
    if (xyz.size() != 3) throw ParameterError("prefer", "", "'" + text + "': expected " + expected);
    prefer.direction =
        Vec3f(parseFloat(xyz[0], "prefer", expected), parseFloat(xyz[1], "prefer", expected),
              parseFloat(xyz[2], "prefer", expected));
    if (prefer.direction->norm() == 0)
      throw ParameterError("prefer", "", "the preferred direction is zero; expected " + expected);
  }
  if (colon != std::string::npos) prefer.k = parseFloat(text.substr(colon + 1), "prefer", expected);
  return prefer;
}

RuleParameterValue parseRuleAssignment(const std::string& assignment) {
  const std::string expected = "RULE.PARAM=VALUE, e.g. density.rate=0.01";
  const auto dot = assignment.find('.'), eq = assignment.find('=');
  if (dot == std::string::npos || eq == std::string::npos || eq < dot)
    throw ParameterError("set", "", "'" + assignment + "': expected " + expected);
  RuleParameterValue p{assignment.substr(0, dot), assignment.substr(dot + 1, eq - dot - 1), 0};
  p.value = parseFloat(assignment.substr(eq + 1), p.rule + "." + p.parameter, expected);
  return p;
}

}  // namespace kinvis
