// kinvis.Simulation: the particle system of the public API, its rules by name, and its state as
// read-only NumPy views.
#include <pybind11/stl.h>

#include "module.hpp"

namespace kinvis::python {
namespace {

/// A simulation with its input kept alive, and the state arrays NumPy views look at. The
/// library keeps positions and directions as separate x, y, z arrays whose storage moves when a
/// step reorders the slots; the views look at (N, 3) buffers owned here instead, refreshed at
/// the end of every step() once a view has been handed out (one copy per call, not per access).
class PySimulation {
 public:
  PySimulation(LoadedInput input, const SimulationSetup& setup)
      : input_(std::move(input)), setup_(setup), sim_(makeSimulation(setup, input_.domain)) {
    mirror();
  }

  void step(int steps) {
    if (steps < 0) throw ParameterError("steps", "", "expected 0 or more steps");
    SignalCheck signals;
    bool interrupted = false;
    {
      py::gil_scoped_release release;
      for (int s = 0; s < steps; ++s) {
        sim_->step();
        if (signals.raised()) {
          interrupted = true;
          break;
        }
      }
    }
    mirror();
    if (interrupted) SignalCheck::rethrow();
  }

  Simulation& simulation() { return *sim_; }
  const LoadedInput& input() const { return input_; }

  /// A read-only NumPy view of one of the buffers mirror() fills, (N,) or (N, columns), kept alive
  /// by the Python simulation object `self`.
  template <class T>
  static py::array view(py::object self, std::vector<T> PySimulation::*buffer, py::ssize_t columns) {
    PySimulation& sim = self.cast<PySimulation&>();
    const py::ssize_t n = py::ssize_t(sim.sim_->particles().size());
    std::vector<py::ssize_t> shape{n};
    if (columns > 1) shape.push_back(columns);
    py::array out = py::array_t<T>(shape, (sim.*buffer).data(), self);
    out.attr("setflags")(py::arg("write") = false);
    return out;
  }

  /// A new simulation on the same input (the same domain, shared, not rebuilt) and the same setup,
  /// with another particle budget.
  std::shared_ptr<PySimulation> withParticles(size_t particles) const {
    SimulationSetup setup = setup_;
    setup.options.particles = particles;
    return std::make_shared<PySimulation>(input_, setup);
  }

  void mirror() {
    const ParticleSet& p = sim_->particles();
    const size_t n = p.size();
    positions_.resize(3 * n), directions_.resize(3 * n), ids_.resize(n), ages_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      positions_[3 * i] = p.px[i], positions_[3 * i + 1] = p.py[i], positions_[3 * i + 2] = p.pz[i];
      directions_[3 * i] = p.dx[i], directions_[3 * i + 1] = p.dy[i], directions_[3 * i + 2] = p.dz[i];
    }
    std::copy(p.id.begin(), p.id.end(), ids_.begin());
    std::copy(p.age.begin(), p.age.end(), ages_.begin());
    // The local frames at the particles (normal, principal curvatures, |grad f|), sampled where
    // the particles now are.
    const LocalFrames& f = sim_->frames();
    normals_.assign(3 * n, 0.f), curvatures_.assign(2 * n, 0.f), gradients_.assign(n, 0.f);
    principal_.assign(3 * n, 0.f), anisotropies_.assign(n, 0.f);
    if (f.nx.size() == n)
      for (size_t i = 0; i < n; ++i) {
        normals_[3 * i] = f.nx[i], normals_[3 * i + 1] = f.ny[i], normals_[3 * i + 2] = f.nz[i];
        principal_[3 * i] = f.cx[i], principal_[3 * i + 1] = f.cy[i], principal_[3 * i + 2] = f.cz[i];
        anisotropies_[i] = f.anisotropy[i];
        curvatures_[2 * i] = f.k1[i], curvatures_[2 * i + 1] = f.k2[i];
        gradients_[i] = f.gradientMagnitude[i];
      }
  }

  // The buffers mirror() fills and the NumPy views look at (each property names its own).
  std::vector<float> positions_, directions_, ages_, normals_, curvatures_, gradients_, principal_,
      anisotropies_;
  std::vector<uint32_t> ids_;

 private:
  LoadedInput input_;
  SimulationSetup setup_;
  std::unique_ptr<Simulation> sim_;
};

/// sim.rules["pcd"]: a rule's on/off switch and parameters as attributes (range-checked).
struct RuleRef {
  std::shared_ptr<PySimulation> owner;  // keeps the simulation alive
  std::string name;

  Rule& rule() const { return *owner->simulation().rule(name); }
};

struct RuleMap {
  std::shared_ptr<PySimulation> owner;
};

py::dict metricsOf(PySimulation& self, double seconds) {
  Simulation& sim = self.simulation();
  SimulationMetrics m;
  {
    py::gil_scoped_release release;
    m = measure(sim);
  }
  py::dict d;
  for (const MetricValue& v : metricValues(m, sim, seconds)) d[v.name.c_str()] = v.value;
  d["seed"] = sim.options().seed;
  py::list enabled;
  py::dict parameters;
  for (auto& rule : sim.rules()) {
    if (rule->enabled) enabled.append(rule->name());
    py::dict r;
    r["enabled"] = rule->enabled;
    for (const RuleParam& p : rule->params()) r[p.name.c_str()] = *p.value;
    parameters[rule->name().c_str()] = r;
  }
  d["rules"] = py::dict(py::arg("enabled") = enabled, py::arg("parameters") = parameters);
  return d;
}

}  // namespace

void bindSimulation(py::module_& m) {
  m.def(
      "rule_parameters",
      [] {
        py::dict out;
        for (const std::string& name : ruleNames()) {
          const std::unique_ptr<Rule> rule = makeRule(name);
          py::dict params;
          for (const RuleParam& p : rule->params())
            params[p.name.c_str()] = py::dict(py::arg("value") = *p.value, py::arg("min") = p.min,
                                              py::arg("max") = p.max, py::arg("doc") = p.description);
          out[name.c_str()] = py::dict(py::arg("enabled") = rule->enabled, py::arg("parameters") = params);
        }
        return out;
      },
      "Every rule with whether it is on by default and its parameters' defaults, ranges and docs,\n"
      "without a simulation: {rule: {'enabled': bool, 'parameters': {name: {value, min, max, doc}}}}.");
  py::class_<RuleRef>(m, "Rule", "One rule of a Simulation: `enabled` and its parameters as attributes.")
      .def_property_readonly("name", [](const RuleRef& r) { return r.name; })
      .def_property(
          "enabled", [](const RuleRef& r) { return r.rule().enabled; },
          [](RuleRef& r, bool on) { r.rule().enabled = on; })
      .def_property_readonly(
          "parameters",
          [](const RuleRef& r) {
            py::dict d;
            for (const RuleParam& p : r.rule().params())
              d[p.name.c_str()] = py::dict(py::arg("value") = *p.value, py::arg("min") = p.min,
                                           py::arg("max") = p.max, py::arg("doc") = p.description);
            return d;
          },
          "Every parameter with its value, range and description.")
      .def("__getattr__",
           [](const RuleRef& r, const std::string& name) {
             for (const RuleParam& p : r.rule().params())
               if (p.name == name) return *p.value;
             throw py::attribute_error("rule '" + r.name + "' has no parameter '" + name + "'");
           })
      .def("__setattr__",
           [](RuleRef& r, const std::string& name, py::object value) {
             if (name == "enabled") {
               r.rule().enabled = value.cast<bool>();
               return;
             }
             setRuleParameter(r.owner->simulation(), r.name, name, value.cast<float>());
           },
           WithClassicNumbers())
      .def("__repr__", [](const RuleRef& r) {
        std::string s = "<kinvis.Rule " + r.name + (r.rule().enabled ? " on" : " off");
        for (const RuleParam& p : r.rule().params()) s += " " + p.name + "=" + std::to_string(*p.value);
        return s + ">";
      }, WithClassicNumbers());

  py::class_<RuleMap>(m, "Rules", "The rules of a Simulation by name: sim.rules['pcd'].k = 0.2.")
      .def("__getitem__",
           [](const RuleMap& map, const std::string& name) {
             if (!map.owner->simulation().rule(name)) throw py::key_error("no rule '" + name + "'");
             return RuleRef{map.owner, name};
           })
      .def("__contains__", [](const RuleMap& map, const std::string& name) { return map.owner->simulation().rule(name) != nullptr; })
      .def("__len__", [](const RuleMap& map) { return map.owner->simulation().rules().size(); })
      .def("keys", [](const RuleMap& map) {
        std::vector<std::string> names;
        for (auto& r : map.owner->simulation().rules()) names.push_back(r->name());
        return names;
      })
      .def("__iter__", [](const RuleMap& map) {
        py::list names;
        for (auto& r : map.owner->simulation().rules()) names.append(r->name());
        return names.attr("__iter__")();
      });

  static const std::string doc =
      R"doc(The particle system of Sec. IV on a mesh or on the level sets of a volume.

Simulation(source, **keywords): source a Mesh, a Volume, or a path / builtin:NAME string.
The same seed gives the same particles as `kinvis simulate --seed`. Two keywords are no job
option: down=(x, y, z), the world direction prefer='down' means (default: down the view render
starts with), and owned_box=((x0, y0, z0), (x1, y1, z1)), the world box a volume's particles are
born and move in (the samples outside it only shape the fields: one MPI rank's piece with its
ghost layers). The others are the job options (kinvis.option_schema(), checked as the command
line checks them); None leaves an option at its default:
)doc" + keywordHelp(simulationGroups());
  py::class_<PySimulation, std::shared_ptr<PySimulation>>(m, "Simulation", doc.c_str())
      .def(py::init([](py::object source, py::kwargs kwargs) {
             py::dict options = kwargs.attr("copy")();
             const bool downGiven = options.contains("down");
             const JobOptions job = jobOptionsOf(options, simulationGroups());
             rejectUnknown(options, "Simulation");
             LoadedInput input = inputOf(source, job);
             SimulationSetup setup = job.simulation;
             // "down" is down the view `kinvis render` would start with, as `kinvis simulate` has it.
             if (!downGiven) setup.down = -startCamera(input, "", 1.0f).up;
             py::gil_scoped_release release;
             return std::make_shared<PySimulation>(std::move(input), setup);
           }),
           py::arg("source"), WithClassicNumbers())
      .def(
          "with_particles",
          [](const PySimulation& s, size_t particles) {
            if (particles == 0) throw ParameterError("particles", "", "expected at least 1 particle");
            py::gil_scoped_release release;
            return s.withParticles(particles);
          },
          py::arg("particles"), WithClassicNumbers(),
          "A new Simulation, from step 0, on the same input and with the same keywords but another\n"
          "particle budget. The mesh or volume's derived data (curvature, fields) is shared, not\n"
          "computed again.")
      .def("step", &PySimulation::step, py::arg("steps") = 1, WithClassicNumbers(),
           "Runs `steps` steps with the GIL released; Ctrl-C raises KeyboardInterrupt within 0.1 s.")
      .def_property_readonly(
          "positions", [](py::object self) { return PySimulation::view(self, &PySimulation::positions_, 3); },
          "(N, 3) float32 read-only view of the positions (slots may reorder each step: follow `ids`).")
      .def_property_readonly(
          "directions", [](py::object self) { return PySimulation::view(self, &PySimulation::directions_, 3); },
          "(N, 3) float32 read-only view of the unit directions of motion.")
      .def_property_readonly(
          "ids", [](py::object self) { return PySimulation::view(self, &PySimulation::ids_, 1); },
          "(N,) uint32 read-only view of the particle ids (unique over the run, never reused).")
      .def_property_readonly(
          "ages", [](py::object self) { return PySimulation::view(self, &PySimulation::ages_, 1); },
          "(N,) float32 read-only view of the particle ages, in steps.")
      .def_property_readonly(
          "normals", [](py::object self) { return PySimulation::view(self, &PySimulation::normals_, 3); },
          "(N, 3) float32 read-only view of the unit surface normals at the particles (volume: along\n"
          "the gradient).")
      .def_property_readonly(
          "curvatures", [](py::object self) { return PySimulation::view(self, &PySimulation::curvatures_, 2); },
          "(N, 2) float32 read-only view of the principal curvatures k1, k2 at the particles\n"
          "(1/world units, |k1| >= |k2|).")
      .def_property_readonly(
          "principal_directions",
          [](py::object self) { return PySimulation::view(self, &PySimulation::principal_, 3); },
          "(N, 3) float32 read-only view of the unit first principal directions at the particles\n"
          "(sign arbitrary), what the PCD rule follows.")
      .def_property_readonly(
          "anisotropies", [](py::object self) { return PySimulation::view(self, &PySimulation::anisotropies_, 1); },
          "(N,) float32 read-only view of (|k1| - |k2|) / (|k1| + |k2|) at the particles, in [0, 1].")
      .def_property_readonly(
          "gradient_magnitudes",
          [](py::object self) { return PySimulation::view(self, &PySimulation::gradients_, 1); },
          "(N,) float32 read-only view of |grad f| at the particles (volume; 1 on a mesh).")
      .def_property_readonly(
          "rules", [](std::shared_ptr<PySimulation> self) { return RuleMap{self}; },
          "The rules by name: sim.rules['pcd'].k = 0.2; sim.rules['prefer'].enabled = True.")
      .def_property_readonly("step_count", [](PySimulation& s) { return s.simulation().stepCount(); })
      .def_property_readonly("spacing", [](PySimulation& s) { return s.simulation().spacing(); },
                             "Mean particle spacing sqrt(area / N), world units.")
      .def_property(
          "speed", [](PySimulation& s) { return s.simulation().speed(); },
          [](PySimulation& s, float v) {
            if (!(v >= 0)) throw ParameterError("speed", "", "expected 0 or more world units per step");
            s.simulation().setSpeed(v);
          },
          "World units moved per step.")
      .def(
          "metrics", [](PySimulation& s, double seconds) { return metricsOf(s, seconds); },
          py::arg("seconds") = 0.0, WithClassicNumbers(),
          "The metrics of the current state, under the names of `kinvis simulate --metrics` (a dict).")
      .def("__len__", [](PySimulation& s) { return s.simulation().particles().size(); });
}

}  // namespace kinvis::python
