// Keyword arguments of kinvis.Simulation, kinvis.render, kinvis.render_video, kinvis.bake and kinvis.play as
// the library's typed job options. Every keyword that is a job option is a row of the library's
// option schema (kinvis/api/option_schema.hpp): its spelling, documentation, range and choices
// come from there, and its Python value is written as the option's text and set through
// kinvis::setOption, the setter the command line and presets use. There is no table here.
#include <pybind11/stl.h>

#include <cstdio>
#include <functional>
#include <sstream>

#include "kinvis/api/job_options.hpp"
#include "kinvis/api/option_schema.hpp"
#include "module.hpp"

namespace kinvis::python {
namespace {

std::string typeName(py::handle v) { return py::str(v.get_type().attr("__name__")); }

py::type_error wrongType(const std::string& keyword, const std::string& expected, py::handle v) {
  return py::type_error(keyword + "=: expected " + expected + ", got " + typeName(v));
}

bool isNumber(py::handle v) {
  if (py::isinstance<py::bool_>(v) || py::isinstance<py::str>(v) || PySequence_Check(v.ptr())) return false;
  return PyIndex_Check(v.ptr()) || PyFloat_Check(v.ptr()) || py::hasattr(v, "__float__");
}

bool isSequence(py::handle v) {
  return !py::isinstance<py::str>(v) && !py::isinstance<py::dict>(v) && PySequence_Check(v.ptr());
}

// A number as option text: integers exactly (seeds use 64 bits), reals as Python's shortest
// round-trip spelling.
std::string numberText(py::handle v) {
  if (PyIndex_Check(v.ptr())) return py::str(py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr())));
  return py::repr(py::float_(py::reinterpret_borrow<py::object>(v)));
}

bool isOnOff(const OptionSpec& spec) {
  return spec.kind == OptionKind::Choice && spec.choices == std::vector<std::string>{"on", "off"};
}

// What a keyword takes: its annotation in the type stubs (_kinvis.pyi, whose OptionText and
// RepeatedText name what textOf and repeatedTexts take) and the same in words, for help() and
// TypeErrors.
struct PythonKind {
  const char* stub;
  const char* words;
};

PythonKind pythonKind(const OptionSpec& spec) {
  if (pythonKeywords(spec).size() > 1) return {"int", "an integer"};
  if (spec.repeatable) return {"RepeatedText", "a dict {KEY: VALUE} or a list of KEY=VALUE texts"};
  switch (spec.kind) {
    case OptionKind::Number: return {"float", "a number"};
    case OptionKind::Integer: return {"int", "an integer"};
    case OptionKind::Flag: return {"bool", "True or False"};
    case OptionKind::Choice:
      return isOnOff(spec) ? PythonKind{"Union[bool, str]", "True, False, 'on' or 'off'"} : PythonKind{"str", "a str"};
    case OptionKind::Text: return {"OptionText", "a str, a number or a sequence of them"};
  }
  return {"", ""};
}

std::string expected(const OptionSpec& spec) { return pythonKind(spec).words; }

// One Python value as the option's text (docs/python.md "Keywords"): numbers as numbers, bools
// as flags (on/off for an on|off choice), strings (and paths) as given, and for text options a
// sequence as its items joined by commas ([] = none), a pair (VALUE, K) whose VALUE is a string or
// a sequence as VALUE:K (prefer=((0, 0, -1), 0.2)).
std::string textOf(const OptionSpec& spec, const std::string& keyword, py::handle v) {
  if (py::isinstance<py::bool_>(v)) {
    if (spec.kind == OptionKind::Flag) return v.cast<bool>() ? "true" : "false";
    if (isOnOff(spec)) return v.cast<bool>() ? "on" : "off";
    throw wrongType(keyword, expected(spec), v);
  }
  const bool numeric = spec.kind == OptionKind::Number || spec.kind == OptionKind::Integer;
  if (isNumber(v)) {
    if (numeric || spec.kind == OptionKind::Text) return numberText(v);
    throw wrongType(keyword, expected(spec), v);
  }
  if (numeric || spec.kind == OptionKind::Flag) throw wrongType(keyword, expected(spec), v);
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::hasattr(v, "__fspath__") && spec.kind == OptionKind::Text)
    return py::module_::import("os").attr("fspath")(v).cast<std::string>();
  if (spec.kind != OptionKind::Text || !isSequence(v)) throw wrongType(keyword, expected(spec), v);
  const py::sequence items = py::reinterpret_borrow<py::sequence>(v);
  if (items.size() == 0) return "none";
  if (items.size() == 2 && !isNumber(items[0]) && isNumber(items[1]))
    return textOf(spec, keyword, items[0]) + ":" + numberText(items[1]);
  std::string out;
  for (py::handle item : items) {
    if (!isNumber(item) && !py::isinstance<py::str>(item)) throw wrongType(keyword, expected(spec), item);
    out += (out.empty() ? "" : ",") + textOf(spec, keyword, item);
  }
  return out;
}

// A repeatable option's texts: a dict {KEY: VALUE} as KEY=VALUE each (parameters={"pcd.k": 0.3}),
// a sequence item by item, a string as one.
std::vector<std::string> repeatedTexts(const OptionSpec& spec, const std::string& keyword, py::handle v) {
  std::vector<std::string> texts;
  if (py::isinstance<py::dict>(v)) {
    for (auto item : py::reinterpret_borrow<py::dict>(v)) {
      if (!py::isinstance<py::str>(item.first)) throw wrongType(keyword, "str keys", item.first);
      texts.push_back(item.first.cast<std::string>() + "=" + textOf(spec, keyword, item.second));
    }
  } else if (isSequence(v)) {
    for (py::handle item : py::reinterpret_borrow<py::sequence>(v)) texts.push_back(textOf(spec, keyword, item));
  } else {
    texts.push_back(textOf(spec, keyword, v));
  }
  return texts;
}

// Takes `keyword` out of `options`: its value, or None when it is not there.
py::object take(py::dict& options, const std::string& keyword) {
  if (!options.contains(keyword.c_str())) return py::none();
  py::object value = options[keyword.c_str()];
  PyDict_DelItemString(options.ptr(), keyword.c_str());
  return value;
}

// A text of parts (size WxH as width=, height=): each part an integer in the option's range, the
// parts not given from its default.
void setParts(JobOptions& job, const OptionSpec& spec, const std::vector<std::string>& keywords, py::dict& options) {
  std::vector<std::string> texts;
  std::stringstream defaults(spec.defaultText);
  for (std::string part; std::getline(defaults, part, 'x');) texts.push_back(part);
  KINVIS_CHECK(texts.size() == keywords.size(), "option '" + spec.name + "' has a default for each part");
  bool given = false;
  for (size_t i = 0; i < keywords.size(); ++i) {
    const py::object v = take(options, keywords[i]);
    if (v.is_none()) continue;
    if (!isNumber(v) || !PyIndex_Check(v.ptr())) throw wrongType(keywords[i], "an integer", v);
    OptionSpec part = spec;
    part.name = keywords[i], part.kind = OptionKind::Integer;
    checkOptionValue(part, v.cast<double>());
    texts[i] = numberText(v), given = true;
  }
  if (!given) return;
  std::string text;
  for (const std::string& t : texts) text += (text.empty() ? "" : "x") + t;
  setOption(job, spec.name, text);
}

/// owned_box=(lo, hi): two (x, y, z) world corners.
Box3 ownedBoxOf(py::handle value) {
  std::vector<std::vector<float>> corners;
  try {
    corners = value.cast<std::vector<std::vector<float>>>();
  } catch (const py::cast_error&) {
    corners.clear();
  }
  if (corners.size() != 2 || corners[0].size() != 3 || corners[1].size() != 3)
    throw ParameterError("owned_box", "", "expected two (x, y, z) world corners, (lo, hi)");
  Box3 box;
  box.lo = Vec3f(corners[0][0], corners[0][1], corners[0][2]);
  box.hi = Vec3f(corners[1][0], corners[1][1], corners[1][2]);
  if (!box.lo.allFinite() || !box.hi.allFinite() || box.empty())
    throw ParameterError("owned_box", "", "expected finite corners with lo <= hi on every axis");
  return box;
}

Vec3f downOf(py::handle v) {
  std::vector<float> xyz;
  try {
    xyz = v.cast<std::vector<float>>();
  } catch (const py::cast_error&) {
    xyz.clear();
  }
  if (xyz.size() != 3) throw ParameterError("down", "", "expected three numbers (x, y, z)");
  return Vec3f(xyz[0], xyz[1], xyz[2]);
}

std::string shown(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// One keyword's line of help: "particles: an integer in [1, 1e+08]; particle budget (...)".
std::string helpLine(const OptionSpec& spec, const std::string& keyword) {
  const bool parts = pythonKeywords(spec).size() > 1;
  std::string line = keyword + ": " + expected(spec);
  if (spec.kind == OptionKind::Number || spec.kind == OptionKind::Integer || parts)
    line += std::string(" in ") + (spec.minExclusive ? "(" : "[") + shown(spec.min) + ", " + shown(spec.max) + "]";
  if (spec.kind == OptionKind::Choice && !isOnOff(spec)) {
    std::string list;
    for (const std::string& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
    line += " (" + list + ")";
  }
  return line + "; " + spec.doc;
}

// The (keyword, doc) pairs of the job options `rows`.
py::list describe(const std::vector<const OptionSpec*>& rows) {
  py::list out;
  for (const OptionSpec* spec : rows)
    for (const std::string& k : pythonKeywords(*spec)) out.append(py::make_tuple(k, spec->doc));
  return out;
}

const char* kindName(OptionKind kind) {
  static const char* const names[] = {"number", "integer", "flag", "choice", "text"};  // OptionKind's order
  return names[int(kind)];
}

bool among(const std::vector<const OptionSpec*>& rows, const OptionSpec& spec) {
  for (const OptionSpec* r : rows)
    if (r == &spec) return true;
  return false;
}

// The Python functions that take a row's keywords (render_video's frames and fps, play's too, as
// explicit arguments).
std::vector<std::string> functionsOf(const OptionSpec& spec) {
  std::vector<std::string> out;
  if (pythonKeywords(spec).empty()) return out;
  if (among(optionRows({optionSpec("dims").group}), spec)) out.push_back("Volume.load");
  if (among(optionRows(simulationGroups()), spec)) out.push_back("Simulation");
  if (among(optionRows(renderGroups(), renderSkips()), spec)) out.push_back("render");
  if (among(optionRows(renderGroups()), spec)) out.push_back("render_video");
  if (among(bakeRows(), spec)) out.push_back("bake");
  if (among(playOptionRows(), spec)) out.push_back("play");
  return out;
}

py::list schemaRows() {
  py::list out;
  for (const OptionSpec& spec : optionSchema()) {
    const bool numeric = spec.kind == OptionKind::Number || spec.kind == OptionKind::Integer;
    const bool parts = pythonKeywords(spec).size() > 1;
    py::dict row;
    row["name"] = spec.name;
    row["parameter"] = parameterName(spec);
    row["keywords"] = pythonKeywords(spec);
    row["elsewhere"] = spec.pythonElsewhere;
    row["group"] = spec.group;
    row["kind"] = kindName(spec.kind);
    row["python_type"] = pythonKind(spec).stub;
    row["min"] = numeric || parts ? py::object(py::float_(spec.min)) : py::none();
    row["max"] = numeric || parts ? py::object(py::float_(spec.max)) : py::none();
    row["min_exclusive"] = spec.minExclusive;
    row["choices"] = spec.choices;
    row["default"] = spec.defaultText;
    row["doc"] = spec.doc;
    row["repeatable"] = spec.repeatable;
    row["functions"] = functionsOf(spec);
    out.append(row);
  }
  return out;
}

}  // namespace

const std::vector<std::string>& simulationGroups() {
  static const std::vector<std::string> groups{optionSpec("particles").group, optionSpec("iso").group,
                                               optionSpec("dims").group};
  return groups;
}

const std::vector<std::string>& renderGroups() {
  static const std::vector<std::string> groups = [] {
    std::vector<std::string> g = simulationGroups();
    for (const char* name : {"size", "tf", "surface_texture"}) g.push_back(optionSpec(name).group);
    return g;
  }();
  return groups;
}

JobOptions jobOptionsOf(py::dict& options, const std::vector<std::string>& groups,
                        const std::vector<std::string>& skip) {
  return jobOptionsOf(options, optionRows(groups, skip));
}

JobOptions jobOptionsOf(py::dict& options, const std::vector<const OptionSpec*>& rows, bool simulation) {
  JobOptions job;
  job.simulation.options.particles = kDefaultParticleBudget;
  for (const OptionSpec* row : rows) {
    const OptionSpec& spec = *row;
    const std::vector<std::string> keywords = pythonKeywords(spec);
    if (keywords.size() > 1) {
      setParts(job, spec, keywords, options);
      continue;
    }
    if (keywords.empty()) continue;
    const py::object value = take(options, keywords[0]);
    if (value.is_none()) continue;
    setOptionValues(job, spec.name,
                    spec.repeatable ? repeatedTexts(spec, keywords[0], value)
                                    : std::vector<std::string>{textOf(spec, keywords[0], value)});
  }
  if (!simulation) return job;
  if (const py::object box = take(options, "owned_box"); !box.is_none()) job.levels.ownedBox = ownedBoxOf(box);
  if (const py::object down = take(options, "down"); !down.is_none()) job.simulation.down = downOf(down);
  return job;
}

std::string keywordHelp(const std::vector<std::string>& groups, const std::vector<std::string>& skip) {
  return keywordHelp(optionRows(groups, skip));
}

std::string keywordHelp(const std::vector<const OptionSpec*>& rows) {
  std::string out;
  for (const OptionSpec* spec : rows)
    for (const std::string& k : pythonKeywords(*spec)) out += "  " + helpLine(*spec, k) + "\n";
  return out;
}

const std::vector<const OptionSpec*>& bakeRows() {
  static const std::vector<const OptionSpec*> rows = [] {
    std::vector<const OptionSpec*> r = optionRows(simulationGroups());
    r.insert(r.end(), bakeOptionRows().begin(), bakeOptionRows().end());
    return r;
  }();
  return rows;
}

std::string pythonSpelling(const std::string& parameter) {
  for (char c : parameter)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.')) return parameter;
  if (parameter.find('.') != std::string::npos) {  // a rule parameter: sim.rules["pcd"].k
    const size_t dot = parameter.find('.');
    return "rules[\"" + parameter.substr(0, dot) + "\"]." + parameter.substr(dot + 1);
  }
  if (const OptionSpec* spec = findOptionSpec(parameter)) {
    const std::vector<std::string> keywords = pythonKeywords(*spec);
    if (keywords.empty()) return spec->pythonElsewhere;
    std::string out;
    for (const std::string& k : keywords) out += (out.empty() ? "" : ", ") + k + "=";
    return out;
  }
  return parameter + "=";
}

void rejectUnknown(const py::dict& options, const char* function) {
  if (options.empty()) return;
  std::string names;
  for (auto item : options) {
    if (!names.empty()) names += ", ";
    names += item.first.cast<std::string>();
  }
  throw py::type_error(std::string(function) + "() got unknown keyword argument(s): " + names +
                       "; see help(kinvis." + function + ") and kinvis.option_schema()");
}

LoadedInput inputOf(py::handle source, const JobOptions& job,
                    std::function<ParticleTransferFunction(const ScalarVolume&)> defaultPtf) {
  LevelSetOptions levels = job.levels;
  levels.defaultPtf = std::move(defaultPtf);
  const bool raw = !job.raw.dims.empty() || !job.raw.type.empty() || !job.raw.spacing.empty();
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    JobOptions file = job;
    file.input = py::module_::import("os").attr("fspath")(source).cast<std::string>();
    InputOptions in = inputOptions(file);
    in.levels = levels;
    py::gil_scoped_release release;
    return loadInput(in);
  }
  if (raw)
    throw ParameterError(!job.raw.dims.empty() ? "dims" : !job.raw.type.empty() ? "type" : "spacing", "",
                         "applies to a raw volume file given by its path only");
  const bool levelOptions = !levels.isovalues.empty() || levels.allLevelSets || !levels.ptfFile.empty() || levels.ownedBox;
  if (py::isinstance<Mesh>(source)) {
    if (levelOptions)
      throw ParameterError(!levels.isovalues.empty() || levels.allLevelSets ? "iso"
                           : !levels.ptfFile.empty()                      ? "ptf"
                                                                          : "owned_box",
                           "", "applies to volumes only");
    return source.cast<const Mesh&>().input();
  }
  if (py::isinstance<Volume>(source)) {
    const Volume& v = source.cast<const Volume&>();
    py::gil_scoped_release release;
    return volumeInput(v.volume, levels, v.name);
  }
  throw py::type_error("expected a kinvis.Mesh, a kinvis.Volume, or a path or builtin:NAME string");
}

void bindOptions(py::module_& m) {
  m.def("option_schema", &schemaRows, WithClassicNumbers(),
        "The job options (the library's one option schema, docs/api.md \"Options\") as dicts: name, the\n"
        "Python keywords that set it (size: width and height) or where Python sets it instead\n"
        "(elsewhere), the parameter errors name (parameter), group, kind, python_type, min, max, min_exclusive,\n"
        "choices, default, doc, repeatable, and the functions that take its keywords.");
  m.def("simulation_keywords", [] { return describe(optionRows(simulationGroups())); }, WithClassicNumbers(),
        "The job-option keywords of Simulation (and of render, render_video, bake) as (keyword, doc) pairs,\n"
        "from kinvis.option_schema(); Simulation also takes down= and owned_box=.");
  m.def("render_keywords", [] {
          py::list all = describe(optionRows(renderGroups())), out;
          const py::list simulation = describe(optionRows(simulationGroups()));
          for (py::handle row : all)
            if (!simulation.contains(row)) out.append(row);
          return out;
        },
        WithClassicNumbers(), "The job-option keywords render and render_video add to simulation_keywords(), as (keyword, doc) pairs.");
  m.def("bake_keywords", [] { return describe(bakeOptionRows()); }, WithClassicNumbers(),
        "The job-option keywords bake adds to simulation_keywords(), as (keyword, doc) pairs.");
  m.def("play_keywords", [] { return describe(playOptionRows()); }, WithClassicNumbers(),
        "The job-option keywords of play (its own and render's rows it shares), as (keyword, doc) pairs.");
  m.attr("DEFAULT_SPEED_PER_DIAGONAL") = kDefaultSpeedPerDiagonal;
  m.def("field_margin", &fieldMarginSamples, py::arg("scale") = 1.0,
        "Ghost layers (grid samples along each axis) a piece of a volume needs beyond its owned_box= for its\n"
        "fields there to be the whole volume's, at derivative scale= (docs/paraview.md).");
}

}  // namespace kinvis::python
