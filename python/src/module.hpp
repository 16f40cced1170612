#pragma once
// Shared pieces of the kinvis extension module (docs/python.md): the Python objects that wrap the
// public C++ API (kinvis/kinvis.hpp), and how keyword arguments become its typed settings.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/kinvis.hpp"

namespace kinvis::python {

namespace py = pybind11;

/// Held by every binding that reaches the library's readers, writers, option parsing or renderer:
/// kinvis reads "0.5" as a half and writes it so in a Python that has set a locale whose decimal
/// separator is a comma (core/classic_numbers.hpp).
using WithClassicNumbers = py::call_guard<ClassicNumbers>;

/// A triangle mesh (kinvis.Mesh). The surface domain (with its curvature) is built once, on
/// first use, and shared by every simulation and render of the mesh.
class Mesh {
 public:
  Mesh(TriMesh mesh, std::string name);
  const TriMesh& mesh() const { return state_->mesh; }
  const std::string& name() const { return state_->name; }
  /// The loaded input (built on first call; thread-safe).
  const LoadedInput& input() const;

 private:
  struct State {
    TriMesh mesh;
    std::string name;
    std::once_flag once;
    LoadedInput input;
  };
  std::shared_ptr<State> state_;
};

/// A scalar volume (kinvis.Volume); level sets are chosen per simulation or render.
struct Volume {
  std::shared_ptr<const ScalarVolume> volume;
  std::string name;
};

/// Raises KeyboardInterrupt (or the pending Python error) in a long call: polled with the GIL
/// released, it takes the GIL at most every 100 ms to run Python's signal handlers.
class SignalCheck {
 public:
  /// Whether a signal handler raised; the error stays set for rethrow().
  bool raised();
  /// Throws the pending Python error (KeyboardInterrupt when none is set).
  [[noreturn]] static void rethrow();

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  bool raised_ = false;
};

/// The RunControl of a long call: `signals` polled for Ctrl-C, `progress` (a callable or None)
/// called with the GIL held after each frame. Both must outlive the call.
RunControl pythonControl(SignalCheck& signals, const py::object& progress);

/// What render() and render_video() run: the input, the simulation, the picture settings and the
/// frames (and the video's rate), from their keyword arguments (the budget chosen from the view when `particles` is not given).
struct RenderJob {
  LoadedInput input;
  SimulationSetup setup;
  RenderSettings settings;
  int frames = 1;
  double fps = 30;
};
RenderJob renderJobOf(py::handle source, py::dict& options, const char* function);

/// The input a simulation or render runs on: a Mesh, a Volume (with the level-set options of
/// `job`), or a path / builtin spec string loaded like the command line's INPUT (with the raw
/// volume options too). `defaultPtf`: a volume's particle TF when no level-set keyword is given
/// (empty: the default isovalue).
LoadedInput inputOf(py::handle source, const JobOptions& job,
                    std::function<ParticleTransferFunction(const ScalarVolume&)> defaultPtf = {});

/// The schema groups whose options Simulation (and bake) take as keywords, and those render and
/// render_video take.
const std::vector<std::string>& simulationGroups();
const std::vector<std::string>& renderGroups();
/// The rows of renderGroups() render() does not take (fps: it makes no video).
const std::vector<std::string>& renderSkips();
/// The job options among keyword arguments: each schema row of `groups` (but `skip`) set from
/// its Python keyword through kinvis::setOption, plus down= and owned_box=, the two keywords that
/// are no job option. Keys are removed from `options` as they are used; the particle budget is
/// kDefaultParticleBudget when not given.
JobOptions jobOptionsOf(py::dict& options, const std::vector<std::string>& groups,
                        const std::vector<std::string>& skip = {});
/// The same for the schema rows `rows` (bakeRows(), playOptionRows()); down= and owned_box= only
/// for a call that simulates (`simulation`).
JobOptions jobOptionsOf(py::dict& options, const std::vector<const OptionSpec*>& rows,
                        bool simulation = true);
/// The help lines of those keywords, one per keyword: "particles: an integer in [1, 1e+08]; doc".
std::string keywordHelp(const std::vector<std::string>& groups, const std::vector<std::string>& skip = {});
std::string keywordHelp(const std::vector<const OptionSpec*>& rows);
/// The rows bake takes: the simulation's (simulationGroups()) and bakeOptionRows().
const std::vector<const OptionSpec*>& bakeRows();
/// A library parameter as Python spells it: the schema's keyword (max_memory=, dtype=,
/// parameters=), a rule parameter as rules["pcd"].k.
std::string pythonSpelling(const std::string& parameter);
/// TypeError for any key left in `options`.
void rejectUnknown(const py::dict& options, const char* function);

void bindObjects(py::module_& m);
void bindOptions(py::module_& m);
void bindSimulation(py::module_& m);
void bindRender(py::module_& m);
void bindBake(py::module_& m);

}  // namespace kinvis::python
