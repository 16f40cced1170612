#include "preset.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

#include "kinvis/api/job_options.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/particles/rule.hpp"

namespace kinvis::app {

namespace {

// The parts of --camera that [camera] may hold, in the order they are joined.
const std::vector<std::string> kCameraKeys{"up", "fov", "az", "el", "dist", "eye", "target"};

std::string lineOf(const toml::node& node) {
  return "line " + std::to_string(node.source().begin.line);
}

std::string shortestDouble(double x) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

// One scalar as the text an option would get on the command line.
std::string scalarText(const toml::node& node, const std::string& path, const std::string& key) {
  if (auto s = node.as_string()) return s->get();
  if (auto i = node.as_integer()) return std::to_string(i->get());
  if (auto f = node.as_floating_point()) {
    if (!std::isfinite(f->get()))
      throw InputError(path, lineOf(node), key + ": expected a finite number");
    return shortestDouble(f->get());
  }
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  throw InputError(path, lineOf(node), key + ": expected a string, number or true/false");
}

// A scalar, or an array of scalars (one result each), as option texts.
std::vector<std::string> valueTexts(const toml::node& node, const std::string& path,
                                    const std::string& key) {
  if (auto a = node.as_array()) {
    std::vector<std::string> out;
    for (const toml::node& item : *a) {
      if (item.is_array() || item.is_table())
        throw InputError(path, lineOf(item), key + ": expected a flat list of values");
      out.push_back(scalarText(item, path, key));
    }
    return out;
  }
  if (node.is_table())
    throw InputError(path, lineOf(node), key + ": expected a value, not a table");
  return {scalarText(node, path, key)};
}

// Where a preset's values go: a command's options (--preset) or job options (the viewer's
// "load preset"). Names are the long option names of the file.
class PresetTarget {
 public:
  virtual ~PresetTarget() = default;
  /// One option's values from the preset, at `where` (line N) of `path`.
  virtual void option(const std::string& name, const std::vector<std::string>& texts, const std::string& where) = 0;
  /// The preset's rule parameters RULE.PARAM=VALUE, all of them, at the first one's line.
  virtual void ruleParameters(const std::vector<std::string>& sets, const std::string& where) = 0;
  /// Whether the weight option `name` (pcd, flock, repel, prefer) was given besides the preset,
  /// so it wins over the preset's parameter of the same rule.
  virtual bool weightGiven(const std::string& name) const = 0;
};

// Reads a preset and hands each value to a target.
class PresetReader {
 public:
  PresetReader(PresetTarget& target, std::string path) : target_(target), path_(std::move(path)) {}

  void run() {
    {
      std::ifstream probe(path_);
      if (!probe) throw InputError(path_, "", "cannot open the preset file");
    }
    toml::table root;
    try {
      root = toml::parse_file(path_);
    } catch (const toml::parse_error& e) {
      throw InputError(path_,
                       "line " + std::to_string(e.source().begin.line) + ", column " +
                           std::to_string(e.source().begin.column),
                       std::string(e.description()));
    }
    for (auto&& [key, node] : root) {
      const std::string name(key.str());
      if (name == "rules" && node.is_table())
        rules(*node.as_table());
      else if (name == "camera" && node.is_table())
        camera(*node.as_table());
      else if (auto t = node.as_table())
        flat(*t, name + ".");
      else
        option(name, valueTexts(node, path_, name), node);
    }
    if (!sets_.empty()) target_.ruleParameters(sets_, lineOf(*setNode_));
  }

 private:
  // Keys of a plain table: each one is an option of the same name.
  void flat(const toml::table& table, const std::string& prefix) {
    for (auto&& [key, node] : table) {
      const std::string name(key.str());
      if (node.is_table())
        throw InputError(path_, lineOf(node),
                         "[" + prefix + name +
                             "]: tables inside tables are "
                             "only for [rules.NAME]");
      option(name, valueTexts(node, path_, name), node);
    }
  }

  // [rules]: enabled = [...] and [rules.NAME] parameter tables.
  void rules(const toml::table& table) {
    for (auto&& [key, node] : table) {
      const std::string name(key.str());
      if (name == "enabled") {
        std::vector<std::string> list = valueTexts(node, path_, "rules.enabled");
        std::string joined;
        for (const std::string& r : list) {
          if (!makeRule(r))
            throw InputError(path_, lineOf(node), "rules.enabled: unknown rule '" + r + "'");
          joined += (joined.empty() ? "" : ",") + r;
        }
        option("rules", {joined.empty() ? "none" : joined}, node);
      } else if (auto params = node.as_table()) {
        ruleParams(name, *params);
      } else {
        throw InputError(path_, lineOf(node),
                         "rules." + name + ": expected enabled = [...] or a [rules.NAME] table");
      }
    }
  }

  void ruleParams(const std::string& ruleName, const toml::table& table) {
    std::unique_ptr<Rule> rule = makeRule(ruleName);
    if (!rule) {
      std::string known;
      for (const auto& r : ruleNames()) known += (known.empty() ? "" : ", ") + r;
      throw InputError(path_, lineOf(table),
                       "[rules." + ruleName + "]: unknown rule; expected one of " + known);
    }
    const std::vector<RuleParam> params = rule->params();
    for (auto&& [key, node] : table) {
      const std::string name(key.str());
      const std::string full = ruleName + "." + name;
      const RuleParam* param = nullptr;
      std::string known;
      for (const RuleParam& p : params) {
        known += (known.empty() ? "" : ", ") + p.name;
        if (p.name == name) param = &p;
      }
      if (!param)
        throw InputError(path_, lineOf(node), full + ": unknown parameter; the rule has " + known);
      const auto number = node.value<double>();
      if (!number || node.is_boolean())
        throw InputError(path_, lineOf(node), full + ": expected a number");
      if (!(*number >= param->min && *number <= param->max))
        throw InputError(path_, lineOf(node),
                         full + " = " + shortestDouble(*number) + ": out of range [" +
                             shortestDouble(param->min) + ", " + shortestDouble(param->max) + "]");
      if (overriddenByWeightOption(ruleName, name)) continue;
      sets_.push_back(full + "=" + shortestDouble(*number));
      if (!setNode_) setNode_ = &node;
    }
  }

  // The weight options (--pcd 0.2, --prefer X,Y,Z:K) set these parameters; given on the command
  // line they win over the preset's.
  bool overriddenByWeightOption(const std::string& rule, const std::string& param) const {
    if ((rule == "pcd" || rule == "flock" || rule == "repel") && param == "k") return target_.weightGiven(rule);
    return rule == "prefer" && target_.weightGiven("prefer");
  }

  // [camera]: the parts of a --camera spec (view = a view name first), and orbit.
  void camera(const toml::table& table) {
    std::string spec;
    const toml::node* first = table.get("view");
    if (first) {
      if (!first->is_string())
        throw InputError(path_, lineOf(*first),
                         "camera.view: expected a view name such as \"front\"");
      spec = **first->as_string();
    }
    for (const std::string& part : kCameraKeys) {
      const toml::node* node = table.get(part);
      if (!node) continue;
      const std::vector<std::string> texts = valueTexts(*node, path_, "camera." + part);
      const size_t want = (part == "up" || part == "eye" || part == "target") ? 3 : 1;
      if (texts.size() != want)
        throw InputError(
            path_, lineOf(*node),
            "camera." + part + ": expected " + (want == 3 ? "[x, y, z]" : "one number"));
      spec += (spec.empty() ? "" : ",") + part + "=";
      for (size_t k = 0; k < texts.size(); ++k) spec += (k ? "," : "") + texts[k];
      if (!first) first = node;
    }
    for (auto&& [key, node] : table) {
      const std::string name(key.str());
      if (name == "orbit")
        option("orbit", valueTexts(node, path_, "camera.orbit"), node);
      else if (name != "view" &&
               std::find(kCameraKeys.begin(), kCameraKeys.end(), name) == kCameraKeys.end())
        throw InputError(path_, lineOf(node),
                         "camera." + name +
                             ": unknown key; expected view, eye, target, up, "
                             "fov, az, el, dist or orbit");
    }
    if (first) option("camera", {spec}, *first);
  }

  void option(const std::string& name, const std::vector<std::string>& texts,
              const toml::node& node) {
    if (name == "preset" || name == "help")
      throw InputError(path_, lineOf(node), name + ": not allowed in a preset");
    if (name == "set") {  // merged with the command line's --set, see run()
      sets_.insert(sets_.end(), texts.begin(), texts.end());
      if (!setNode_) setNode_ = &node;
      return;
    }
    target_.option(name, texts, lineOf(node));
  }

  PresetTarget& target_;
  std::string path_;
  std::vector<std::string> sets_;
  const toml::node* setNode_ = nullptr;
};

// Is `name` (a long option name) an option or the positional argument of `app`?
const CLI::Option* findIn(const CLI::App& app, const std::string& name) {
  if (const CLI::Option* o = app.get_option_no_throw("--" + name)) return o;
  const CLI::Option* positional = app.get_option_no_throw(name);
  return positional && positional->get_positional() ? positional : nullptr;
}

// Is `name` an option of any kinvis command but `command` (so a preset may carry it for another)?
bool knownElsewhere(const CLI::App& command, const std::string& name) {
  const CLI::App* parent = command.get_parent();
  if (!parent) return false;
  for (const CLI::App* sub : parent->get_subcommands([](const CLI::App*) { return true; }))
    if (sub != &command && findIn(*sub, name)) return true;
  return false;
}

InputError unknownKey(const std::string& path, const std::string& where, const std::string& name,
                      const CLI::App& command) {
  return InputError(path, where,
                    "unknown key '" + name + "'; keys are the long option names of `kinvis " + command.get_name() +
                        " --help`");
}

// --preset: fills the options of a command that its command line left unset; the option
// callbacks set the values (through kinvis::setOption for the job options).
class CommandTarget : public PresetTarget {
 public:
  CommandTarget(CLI::App& command, std::string path) : command_(command), path_(std::move(path)) {}

  void option(const std::string& name, const std::vector<std::string>& texts, const std::string& where) override {
    CLI::Option* opt = const_cast<CLI::Option*>(findIn(command_, name));
    if (!opt) {
      if (knownElsewhere(command_, name)) return;
      throw unknownKey(path_, where, name, command_);
    }
    if (!opt->get_configurable() || opt->count() > 0) return;  // the command line wins
    opt->add_result(texts);
    runCallback(opt, name, where);
  }

  // Preset parameters first, then the command line's, so the command line wins.
  void ruleParameters(const std::vector<std::string>& sets, const std::string& where) override {
    CLI::Option* set = command_.get_option_no_throw("--set");
    if (!set || !set->get_configurable()) return;
    std::vector<std::string> cli = set->results();
    set->clear();
    set->add_result(sets);
    set->add_result(cli);
    runCallback(set, "rules", where);
  }

  bool weightGiven(const std::string& name) const override {
    const CLI::Option* o = command_.get_option_no_throw("--" + name);
    return o && o->count() > 0;
  }

 private:
  void runCallback(CLI::Option* opt, const std::string& name, const std::string& where) {
    try {
      opt->run_callback();
    } catch (const CLI::ParseError& e) {
      throw InputError(path_, where, name + ": " + e.what());
    } catch (const InputError& e) {
      throw InputError(path_, where, name + ": " + commandLineMessage(e));
    }
  }

  CLI::App& command_;
  std::string path_;
};

// The viewer's "load preset": every value through kinvis::setOption into job options; keys
// that are options of a kinvis command but not job options are skipped.
class JobOptionsTarget : public PresetTarget {
 public:
  JobOptionsTarget(JobOptions& options, const CLI::App& command, std::string path)
      : options_(options), command_(command), path_(std::move(path)) {}

  void option(const std::string& name, const std::vector<std::string>& texts, const std::string& where) override {
    std::string api = name;
    std::replace(api.begin(), api.end(), '-', '_');
    if (name == "input") {
      if (texts.size() != 1) throw InputError(path_, where, "input: expected one value");
      options_.input = texts[0];
    } else if (findOptionSpec(api)) {
      set(api, texts, name, where);
    } else if (!findIn(command_, name) && !knownElsewhere(command_, name)) {
      throw unknownKey(path_, where, name, command_);
    }
  }

  void ruleParameters(const std::vector<std::string>& sets, const std::string& where) override {
    set("set", sets, "rules", where);
  }

  bool weightGiven(const std::string&) const override { return false; }

 private:
  void set(const std::string& api, const std::vector<std::string>& texts, const std::string& name,
           const std::string& where) {
    try {
      setOptionValues(options_, api, texts);
    } catch (const InputError& e) {
      throw InputError(path_, where, name + ": " + commandLineMessage(e));
    }
  }

  JobOptions& options_;
  const CLI::App& command_;
  std::string path_;
};

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", unsigned(c));
      out += buffer;
    } else
      out += c;
  }
  return out + "\"";
}

}  // namespace

void addPresetOption(CLI::App& command, std::string& path) {
  command
      .add_option("--preset", path,
                  "TOML file with option values (keys = long option names); the command line wins")
      ->each([&command, &path](const std::string& file) {
        path = file;  // each() replaces the callback that would have stored it
        applyPreset(command, file);
      });
}

void applyPreset(CLI::App& command, const std::string& path) {
  CommandTarget target(command, path);
  PresetReader(target, path).run();
}

JobOptions presetOptions(const std::string& path, const CLI::App& command, JobOptions options) {
  JobOptionsTarget target(options, command, path);
  PresetReader(target, path).run();
  return options;
}

std::string shortestFloat(float x) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  std::string s(buffer, r.ptr);
  // TOML floats need a '.' or an exponent; integers would read as integers (fine for options,
  // but keep the type visible).
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

PresetWriter::PresetWriter() {
  text_ =
      "# kinvis preset: read by `kinvis render|simulate|view --preset FILE`.\n"
      "# Keys are the long option names; options on the command line win.\n";
}

void PresetWriter::comment(const std::string& text) {
  text_ += "# " + text + "\n";
}

void PresetWriter::table(const std::string& name) {
  text_ += "\n[" + name + "]\n";
}

void PresetWriter::value(const std::string& key, const std::string& text) {
  text_ += key + " = " + quoted(text) + "\n";
}

void PresetWriter::value(const std::string& key, long long number) {
  text_ += key + " = " + std::to_string(number) + "\n";
}

void PresetWriter::value(const std::string& key, float number) {
  text_ += key + " = " + shortestFloat(number) + "\n";
}

void PresetWriter::value(const std::string& key, bool flag) {
  text_ += key + " = " + (flag ? "true" : "false") + "\n";
}

void PresetWriter::value(const std::string& key, const std::vector<float>& numbers) {
  std::string list;
  for (float x : numbers) list += (list.empty() ? "" : ", ") + shortestFloat(x);
  text_ += key + " = [" + list + "]\n";
}

void PresetWriter::value(const std::string& key, const std::vector<std::string>& texts) {
  std::string list;
  for (const std::string& t : texts) list += (list.empty() ? "" : ", ") + quoted(t);
  text_ += key + " = [" + list + "]\n";
}

}  // namespace kinvis::app
