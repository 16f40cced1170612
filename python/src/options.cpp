// Keyword arguments of kinvis.Simulation, kinvis.render and kinvis.render_video as the library's
// typed settings. A keyword that is a job option takes its documentation and its range or choices
// from the library's option schema (kinvis/api/option_schema.hpp), as the command line does; the
// tables here only say which field it sets (kinvis.simulation_keywords(), kinvis.render_keywords()).
#include <pybind11/stl.h>

#include <functional>
#include <map>

#include "kinvis/look/particle_style.hpp"
#include "kinvis/volume/transfer_function.hpp"
#include "kinvis/volume/volume_fields.hpp"
#include "kinvis/api/option_schema.hpp"
#include "module.hpp"

namespace kinvis::python {
namespace {

template <class Settings>
struct Keyword {
  const char* name;
  const char* doc;
  std::function<void(Settings&, py::handle)> set;
};

std::optional<float> optionalFloat(py::handle v) {
  if (v.is_none()) return std::nullopt;
  return v.cast<float>();
}

Vec3f vec3(py::handle v, const char* name) {
  const auto list = v.cast<std::vector<float>>();
  if (list.size() != 3) throw ParameterError(name, "", "expected three numbers (x, y, z)");
  return Vec3f(list[0], list[1], list[2]);
}

const std::vector<Keyword<SimulationSetup>>& simulationKeywords() {
  using S = SimulationSetup;
  static const std::vector<Keyword<S>> table = {
      {"particles", nullptr,
       [](S& s, py::handle v) { s.options.particles = v.cast<size_t>(); }},
      {"seed", nullptr,
       [](S& s, py::handle v) { s.options.seed = v.cast<uint64_t>(); }},
      {"speed", nullptr,
       [](S& s, py::handle v) { s.options.speed = v.cast<float>(); }},
      {"lifetime", nullptr,
       [](S& s, py::handle v) { s.options.lifetime = v.cast<float>(); }},
      {"flock_radius", nullptr,
       [](S& s, py::handle v) { s.options.flockRadius = v.cast<float>(); }},
      {"repel_radius", nullptr,
       [](S& s, py::handle v) { s.options.repelRadius = v.cast<float>(); }},
      {"rules", "exactly these rules: a list of pcd, flock, prefer, repel, density ([] = none)",
       [](S& s, py::handle v) {
         if (py::isinstance<py::str>(v)) {
           const std::string text = v.cast<std::string>();
           std::vector<std::string> names;
           size_t start = 0;
           while (start <= text.size()) {
             const size_t comma = text.find(',', start);
             const std::string item = text.substr(start, comma - start);
             if (!item.empty()) names.push_back(item);
             if (comma == std::string::npos) break;
             start = comma + 1;
           }
           s.rules.enabled = names;
         } else {
           s.rules.enabled = v.cast<std::vector<std::string>>();
         }
       }},
      {"pcd", nullptr,
       [](S& s, py::handle v) { s.rules.pcd = optionalFloat(v); }},
      {"flock", nullptr,
       [](S& s, py::handle v) { s.rules.flock = optionalFloat(v); }},
      {"repel", nullptr,
       [](S& s, py::handle v) { s.rules.repel = optionalFloat(v); }},
      {"prefer", "preferred direction (Eq. 4), turns the rule on: 'down', (x, y, z), or a tuple ((x, y, z) | 'down', k)",
       [](S& s, py::handle v) {
         if (v.is_none()) return;
         PreferSetup p;
         py::handle direction = v;
         if (py::isinstance<py::tuple>(v) && py::len(v) == 2) {
           direction = v.cast<py::tuple>()[0];
           p.k = v.cast<py::tuple>()[1].cast<float>();
         }
         if (py::isinstance<py::str>(direction)) {
           if (direction.cast<std::string>() != "down")
             throw ParameterError("prefer", "", "expected 'down' or a world direction (x, y, z)");
         } else {
           p.direction = vec3(direction, "prefer");
         }
         s.rules.prefer = p;
       }},
      {"density", "density control by lifetimes on (True) or off (False)",
       [](S& s, py::handle v) {
         if (!v.is_none()) s.rules.density = v.cast<bool>();
       }},
      {"parameters", "rule parameters {'density.rate': 0.01, ...}, each range-checked",
       [](S& s, py::handle v) {
         for (auto item : v.cast<py::dict>()) {
           const std::string key = item.first.cast<std::string>();
           const size_t dot = key.find('.');
           if (dot == std::string::npos)
             throw ParameterError("parameters", "", "'" + key + "': expected RULE.PARAM, e.g. density.rate");
           s.rules.parameters.push_back({key.substr(0, dot), key.substr(dot + 1), item.second.cast<float>()});
         }
       }},
      {"down", "the world direction 'down' means for prefer='down' (rendering: down the screen)",
       [](S& s, py::handle v) { s.down = vec3(v, "down"); }},
  };
  return table;
}

ParticleShape shapeOf(py::handle v) { return parseParticleShape(v.cast<std::string>(), "shape"); }

Vec3f colorOf(py::handle v, const char* name) {
  if (py::isinstance<py::str>(v)) return parseColor(v.cast<std::string>(), name);
  return vec3(v, name);
}

const std::vector<Keyword<RenderSettings>>& renderKeywords() {
  using R = RenderSettings;
  static const std::vector<Keyword<R>> table = {
      {"width", "image width in pixels (8..8192)", [](R& r, py::handle v) { r.width = v.cast<int>(); }},
      {"height", "image height in pixels (8..8192)", [](R& r, py::handle v) { r.height = v.cast<int>(); }},
      {"warmup", nullptr, [](R& r, py::handle v) { r.warmup = v.cast<int>(); }},
      {"steps_per_frame", nullptr, [](R& r, py::handle v) { r.stepsPerFrame = v.cast<int>(); }},
      {"camera", nullptr,
       [](R& r, py::handle v) { r.camera = v.cast<std::string>(); }},
      {"orbit", nullptr,
       [](R& r, py::handle v) { r.orbit = v.cast<float>(); }},
      {"shape", nullptr,
       [](R& r, py::handle v) { r.style.shape = shapeOf(v); }},
      {"color", "particle colour modes joined by '+': constant, lighting, direction, curvature, gradient, view",
       [](R& r, py::handle v) { r.style.colorModes = parseColorModes(v.cast<std::string>(), "color"); }},
      {"particle_color", "base particle colour: '#rrggbb', a name, or (r, g, b) in [0, 1]",
       [](R& r, py::handle v) { r.style.color = colorOf(v, "particle_color"); }},
      {"particle_size", nullptr,
       [](R& r, py::handle v) { r.style.sizePixels = v.cast<float>(); }},
      {"color_smoothing", nullptr,
       [](R& r, py::handle v) { r.style.colorBlend = v.cast<float>(); }},
      {"background", nullptr, [](R& r, py::handle v) { r.scene.background = colorOf(v, "background"); }},
      {"surface_color", nullptr, [](R& r, py::handle v) { r.scene.surface.color = colorOf(v, "surface_color"); }},
      {"gooch", nullptr, [](R& r, py::handle v) { r.scene.surface.gooch = v.cast<bool>(); }},
      {"tf", nullptr,
       [](R& r, py::handle v) {
         if (!v.is_none()) r.tf = TransferFunction::loadOrPreset(v.cast<std::string>());
       }},
      {"volume_step", nullptr, [](R& r, py::handle v) { r.scene.volume.stepVoxels = v.cast<float>(); }},
      {"volume_opacity", nullptr, [](R& r, py::handle v) { r.scene.volume.opacityScale = v.cast<float>(); }},
      {"view_budget", "zoom-aware budget (Sec. VIII): particles outside the view move into it",
       [](R& r, py::handle v) { r.viewBudget = v.cast<bool>(); }},
      {"surface_texture", nullptr,
       [](R& r, py::handle v) { r.texture.spec = v.cast<std::string>(); }},
  };
  return table;
}

/// The schema's checks of an option given as a Python value (numbers: range; strings: choices).
void checkWithSchema(const char* name, py::handle value) {
  const OptionSpec* spec = findOptionSpec(name);
  if (!spec || value.is_none() || py::isinstance<py::bool_>(value)) return;
  const bool numeric = spec->kind == OptionKind::Number || spec->kind == OptionKind::Integer;
  if (numeric && (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)))
    checkOptionValue(*spec, value.cast<double>());
  if (spec->kind == OptionKind::Choice && py::isinstance<py::str>(value))
    checkOptionChoice(*spec, value.cast<std::string>());
}

template <class Settings>
const char* docOf(const Keyword<Settings>& k) {
  if (k.doc) return k.doc;
  return optionSpec(k.name).doc.c_str();
}

template <class Settings>
void apply(const std::vector<Keyword<Settings>>& table, Settings& settings, py::dict& options) {
  for (const Keyword<Settings>& k : table) {
    if (!options.contains(k.name)) continue;
    py::object value = options[k.name];
    checkWithSchema(k.name, value);
    try {
      k.set(settings, value);
    } catch (const py::cast_error&) {
      throw py::type_error(std::string(k.name) + "=: cannot use a " +
                           std::string(py::str(value.get_type().attr("__name__"))) + " (" + docOf(k) + ")");
    }
    PyDict_DelItemString(options.ptr(), k.name);
  }
}

template <class Settings>
py::list describe(const std::vector<Keyword<Settings>>& table) {
  py::list out;
  for (const Keyword<Settings>& k : table) out.append(py::make_tuple(k.name, docOf(k)));
  return out;
}

}  // namespace

SimulationSetup simulationSetupOf(py::dict& options) {
  SimulationSetup setup;
  setup.options.particles = kDefaultParticleBudget;
  apply(simulationKeywords(), setup, options);
  return setup;
}

RenderSettings renderSettingsOf(py::dict& options) {
  RenderSettings settings;
  apply(renderKeywords(), settings, options);
  settings.scene.shape = settings.style.shape;
  checkRenderSettings(settings);
  return settings;
}

namespace {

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

}  // namespace

void rejectUnknown(const py::dict& options, const char* function) {
  if (options.empty()) return;
  std::string names;
  for (auto item : options) names += (names.empty() ? "" : ", ") + item.first.cast<std::string>();
  throw py::type_error(std::string(function) + "() got unknown keyword argument(s): " + names +
                       "; see kinvis.simulation_keywords() and kinvis.render_keywords()");
}

LoadedInput inputOf(py::handle source, const py::dict& options,
                    std::function<ParticleTransferFunction(const ScalarVolume&)> defaultPtf) {
  LevelSetOptions levels;
  levels.defaultPtf = std::move(defaultPtf);
  if (options.contains("iso")) {
    py::object iso = options["iso"];
    if (py::isinstance<py::str>(iso)) {
      if (iso.cast<std::string>() != "all")
        throw ParameterError("iso", "", "'" + iso.cast<std::string>() + "': expected isovalues or 'all'");
      levels.allLevelSets = true;
    } else if (!iso.is_none())
      levels.isovalues = py::isinstance<py::float_>(iso) || py::isinstance<py::int_>(iso)
                             ? std::vector<double>{iso.cast<double>()}
                             : iso.cast<std::vector<double>>();
  }
  if (options.contains("ptf") && !options["ptf"].is_none()) levels.ptfFile = options["ptf"].cast<std::string>();
  if (options.contains("scale")) levels.scale = options["scale"].cast<float>();
  if (options.contains("max_memory")) {
    py::object mm = options["max_memory"];
    levels.maxMemoryBytes = py::isinstance<py::str>(mm) ? parseByteSize(mm.cast<std::string>())
                                                        : mm.cast<size_t>();
  }
  if (options.contains("owned_box") && !options["owned_box"].is_none()) levels.ownedBox = ownedBoxOf(options["owned_box"]);
  for (const char* key : {"iso", "ptf", "scale", "max_memory", "owned_box"})
    if (options.contains(key)) PyDict_DelItemString(options.ptr(), key);
  const bool levelOptions = !levels.isovalues.empty() || !levels.ptfFile.empty() || levels.ownedBox;
  if (py::isinstance<Mesh>(source)) {
    if (levelOptions)
      throw ParameterError(!levels.isovalues.empty() ? "iso" : !levels.ptfFile.empty() ? "ptf" : "owned_box", "",
                           "applies to volumes only");
    return source.cast<const Mesh&>().input();
  }
  if (py::isinstance<Volume>(source)) {
    const Volume& v = source.cast<const Volume&>();
    py::gil_scoped_release release;
    return volumeInput(v.volume, levels, v.name);
  }
  if (py::isinstance<py::str>(source)) {
    InputOptions in;
    in.input = source.cast<std::string>();
    in.levels = levels;
    py::gil_scoped_release release;
    return loadInput(in);
  }
  throw py::type_error("expected a kinvis.Mesh, a kinvis.Volume, or a path or builtin:NAME string");
}

void bindOptions(py::module_& m) {
  m.def("simulation_keywords", [] { return describe(simulationKeywords()); },
        "The keyword arguments of Simulation, render and render_video that set the simulation, as (name, doc) pairs;\n"
        "volumes also take iso=, ptf=, scale=, max_memory=, owned_box=.");
  m.def("render_keywords", [] { return describe(renderKeywords()); },
        "The keyword arguments of render and render_video that set the picture, as (name, doc) pairs.");
  m.attr("DEFAULT_SPEED_PER_DIAGONAL") = kDefaultSpeedPerDiagonal;
  m.def("field_margin", &fieldMarginSamples, py::arg("scale") = 1.0,
        "Ghost layers (grid samples along each axis) a piece of a volume needs beyond its owned_box= for its\n"
        "fields there to be the whole volume's, at derivative scale= (docs/paraview.md).");
}

}  // namespace kinvis::python
