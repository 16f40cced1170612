// The kinvis extension module: kinvis._kinvis, imported by the kinvis package (python/kinvis).
// Errors, logging, threads; meshes, volumes and curvature. Simulation and rendering are bound
// in simulation.cpp and render.cpp.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>

#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/mesh/mesh_info.hpp"
#include "kinvis/mesh/topology.hpp"
#include "kinvis/render/batch_control.hpp"
#include "module.hpp"

namespace kinvis::python {

Mesh::Mesh(TriMesh mesh, std::string name) : state_(std::make_shared<State>()) {
  state_->mesh = std::move(mesh);
  state_->name = std::move(name);
}

const LoadedInput& Mesh::input() const {
  std::call_once(state_->once, [&] {
    py::gil_scoped_release release;  // curvature of a large mesh takes a while
    state_->input = meshInput(state_->mesh, state_->name);
  });
  return state_->input;
}

bool SignalCheck::raised() {
  if (raised_) return true;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return false;
  last_ = now;
  py::gil_scoped_acquire gil;
  raised_ = PyErr_CheckSignals() != 0;
  return raised_;
}

void SignalCheck::rethrow() {
  if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

RunControl pythonControl(SignalCheck& signals, const py::object& progress) {
  RunControl c;
  c.cancelled = [&signals] { return signals.raised(); };
  if (progress && !progress.is_none())
    c.progress = [&progress](int done, int total) {
      py::gil_scoped_acquire gil;
      progress(done, total);
    };
  return c;
}

namespace {

// The library's messages go to the standard `logging` module, logger "kinvis": info and debug
// are silent unless the program configures logging, as Python users expect of a library, and
// warnings reach stderr through logging's last-resort handler. The library logs only from the
// thread that called it (which may have released the GIL), so taking the GIL here cannot wait on
// a thread that waits on this one.
void routeLogToPython() {
  log::setSink([](log::Level level, const std::string& message) {
    if (!Py_IsInitialized()) return;
    py::gil_scoped_acquire gil;
    const int pythonLevel = level == log::Level::Warning ? 30 : level == log::Level::Info ? 20 : 10;
    try {
      py::module_::import("logging").attr("getLogger")("kinvis").attr("log")(pythonLevel, message);
    } catch (const py::error_already_set&) {
      // A broken handler must not turn a message into a failure of the call that logged it.
    }
  });
  log::setSpelling(pythonSpelling);
}

/// Checks an array argument before any copy: dimensions, C order, then converts the dtype.
/// Anything numpy makes an array of is taken (nested lists, tuples), as numpy.asarray would.
template <class T>
py::array_t<T> checkedArray(const py::object& given, const char* name, int ndim, py::ssize_t lastDim,
                            const char* kinds) {
  const py::array a = py::array::ensure(given);
  if (!a)
    throw py::value_error(std::string(name) + ": expected an array of numbers (a numpy array or nested lists), got " +
                          std::string(py::str(py::type::of(given).attr("__name__"))));
  if (a.ndim() != ndim || (lastDim > 0 && a.shape(ndim - 1) != lastDim)) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    const std::string wanted = ndim == 3 ? "a 3-D (Z, Y, X) array" : "an (N, 3) array";
    throw py::value_error(std::string(name) + ": expected " + wanted + ", got shape " + shape);
  }
  if (!(a.flags() & py::array::c_style))
    throw py::value_error(std::string(name) +
                          ": expected a C-contiguous array; pass numpy.ascontiguousarray(...)");
  if (std::string(kinds).find(a.dtype().kind()) == std::string::npos)
    throw py::value_error(std::string(name) + ": expected a numeric array of kind '" + kinds +
                          "', got dtype " + std::string(py::str(a.dtype())));
  return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
}

Mesh meshFromArrays(const py::object& vertices, const py::object& faces) {
  const auto v = checkedArray<float>(vertices, "vertices", 2, 3, "fiu");
  const auto f = checkedArray<int64_t>(faces, "faces", 2, 3, "iu");
  TriMesh mesh;
  const py::ssize_t nv = v.shape(0), nf = f.shape(0);
  if (nv < 3) throw py::value_error("vertices: expected at least 3 rows, got " + std::to_string(nv));
  mesh.positions.resize(size_t(nv));
  const float* pv = v.data();
  for (py::ssize_t i = 0; i < nv; ++i) {
    const Vec3f p(pv[3 * i], pv[3 * i + 1], pv[3 * i + 2]);
    if (!p.allFinite())
      throw py::value_error("vertices: row " + std::to_string(i) + " is not finite (NaN or Inf)");
    mesh.positions[size_t(i)] = p;
  }
  mesh.triangles.resize(size_t(nf));
  const int64_t* pf = f.data();
  for (py::ssize_t i = 0; i < nf; ++i)
    for (int k = 0; k < 3; ++k) {
      const int64_t index = pf[3 * i + k];
      if (index < 0 || index >= nv)
        throw py::value_error("faces: row " + std::to_string(i) + " has vertex index " + std::to_string(index) +
                              ", expected 0.." + std::to_string(nv - 1));
      mesh.triangles[size_t(i)][size_t(k)] = int32_t(index);
    }
  if (nf == 0) throw py::value_error("faces: expected at least one triangle");
  warnIfCoordinatesCoarse(mesh, "vertices");
  orientAsNeighbours(mesh, "faces");
  // Arrays keep every vertex where it is: no welding, so per-vertex output matches the rows.
  return Mesh(std::move(mesh), "mesh");
}

Vec3d triple(const py::object& value, const char* name, Vec3d fallback) {
  if (value.is_none()) return fallback;
  const auto list = value.cast<std::vector<double>>();
  if (list.size() != 3) throw py::value_error(std::string(name) + ": expected three numbers (x, y, z)");
  return Vec3d(list[0], list[1], list[2]);
}

Volume volumeFromArray(const py::object& values, const py::object& spacing, const py::object& origin,
                       const py::object& direction) {
  const auto a = checkedArray<float>(values, "array", 3, 0, "fiub");
  ScalarVolume v;
  v.dims = Vec3i(int(a.shape(2)), int(a.shape(1)), int(a.shape(0)));
  v.values.assign(a.data(), a.data() + a.size());
  v.spacing = triple(spacing, "spacing", Vec3d(1, 1, 1));
  v.origin = triple(origin, "origin", Vec3d(0, 0, 0));
  if (!direction.is_none()) {
    const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(direction);
    if (!d || d.ndim() != 2 || d.shape(0) != 3 || d.shape(1) != 3)
      throw py::value_error("direction: expected a 3x3 matrix of direction cosines (columns: the x, y, z axes)");
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) v.direction(r, c) = d.at(r, c);
    v.oriented = true;
  }
  v.source = "array";
  if (!(v.spacing.minCoeff() > 0) || !v.spacing.allFinite())
    throw py::value_error("spacing: expected three positive, finite voxel sizes");
  for (size_t i = 0; i < v.values.size(); ++i)
    if (!std::isfinite(v.values[i]))
      throw py::value_error("array: sample " + std::to_string(i) + " is not finite (NaN or Inf)");
  v.validate();
  return Volume{std::make_shared<const ScalarVolume>(std::move(v)), "array"};
}

Volume loadVolumeFile(const std::string& path, py::kwargs kwargs) {
  py::dict keywords = kwargs.attr("copy")();
  if (keywords.contains("dims") && !keywords.contains("dtype")) keywords["dtype"] = "u8";
  const JobOptions job =
      jobOptionsOf(keywords, optionRows({optionSpec("dims").group}), /*simulation=*/false);
  rejectUnknown(keywords, "Volume.load");
  const RawVolumeOptions raw = parseRawVolumeOptions(job.raw);
  ScalarVolume v;
  {
    py::gil_scoped_release release;
    v = loadVolume(path, raw);
  }
  return Volume{std::make_shared<const ScalarVolume>(std::move(v)), path};
}

py::array_t<float> volumeValues(const Volume& self) {
  const ScalarVolume& v = *self.volume;
  py::array_t<float> out({py::ssize_t(v.dims.z()), py::ssize_t(v.dims.y()), py::ssize_t(v.dims.x())},
                         v.values.data(), py::cast(self));
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

py::tuple curvatureOf(const Mesh& mesh, const std::string& method, int rings, int degree) {
  CurvatureOptions options;
  if (method == "height")
    options.method = CurvatureMethod::HeightFit;
  else if (method == "face")
    options.method = CurvatureMethod::FaceTensor;
  else
    throw ParameterError("method", "", "expected 'height' or 'face', got '" + method + "'");
  options.rings = rings;
  options.degree = degree;
  VertexCurvature c;
  {
    py::gil_scoped_release release;
    c = computeCurvature(mesh.mesh(), options);
  }
  const std::vector<int32_t> order = mesh.mesh().fileOrder();
  const py::ssize_t n = py::ssize_t(order.size());
  py::array_t<double> k1(n), k2(n), d1({n, py::ssize_t(3)});
  auto a1 = k1.mutable_unchecked<1>(), a2 = k2.mutable_unchecked<1>();
  auto ad = d1.mutable_unchecked<2>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (py::ssize_t i = 0; i < n; ++i) {
    const int32_t v = order[size_t(i)];
    a1(i) = v < 0 ? nan : c.k1[size_t(v)];
    a2(i) = v < 0 ? nan : c.k2[size_t(v)];
    for (int k = 0; k < 3; ++k) ad(i, k) = v < 0 ? nan : c.d1[size_t(v)][k];
  }
  return py::make_tuple(k1, k2, d1);
}

}  // namespace

void bindObjects(py::module_& m) {
  py::class_<Mesh>(m, "Mesh", R"doc(A triangle mesh particles can flow over.

Mesh(vertices, faces): vertices an (N, 3) float array of world positions, faces an (M, 3)
integer array of vertex indices (counter-clockwise). Rows are kept in their order: per-vertex
results (curvature) come back in the same order. Mesh.load(path) reads OBJ, PLY, OFF, STL and
glTF files; kinvis.builtin("torus?R=1&r=0.4") makes a builtin shape.)doc")
      .def(py::init(&meshFromArrays), py::arg("vertices"), py::arg("faces"), WithClassicNumbers())
      .def_static(
          "load",
          [](const std::string& path) {
            TriMesh mesh;
            {
              py::gil_scoped_release release;
              mesh = loadMesh(path);
            }
            return Mesh(std::move(mesh), path);
          },
          py::arg("path"), WithClassicNumbers(),
          "Reads a mesh file (OBJ, PLY, OFF, STL, glTF); per-vertex results follow the file's vertex order.")
      .def_property_readonly(
          "vertices",
          [](const Mesh& self) {
            const TriMesh& t = self.mesh();
            py::array_t<float> out({py::ssize_t(t.positions.size()), py::ssize_t(3)});
            auto a = out.mutable_unchecked<2>();
            for (size_t i = 0; i < t.positions.size(); ++i)
              for (int k = 0; k < 3; ++k) a(py::ssize_t(i), k) = t.positions[i][k];
            return out;
          },
          "(N, 3) float32 copy of the vertex positions, in kinvis's order (welded for files).")
      .def_property_readonly(
          "faces",
          [](const Mesh& self) {
            const TriMesh& t = self.mesh();
            py::array_t<int32_t> out({py::ssize_t(t.triangles.size()), py::ssize_t(3)});
            auto a = out.mutable_unchecked<2>();
            for (size_t i = 0; i < t.triangles.size(); ++i)
              for (int k = 0; k < 3; ++k) a(py::ssize_t(i), k) = t.triangles[i][size_t(k)];
            return out;
          },
          "(M, 3) int32 copy of the triangles (indices into vertices).")
      .def_property_readonly("name", &Mesh::name, "The file or builtin the mesh came from ('mesh' for arrays).")
      .def_property_readonly("area", [](const Mesh& self) { return self.mesh().area(); }, "Surface area, world units squared.")
      .def("__repr__", [](const Mesh& self) {
        return "<kinvis.Mesh " + self.name() + ": " + std::to_string(self.mesh().vertexCount()) + " vertices, " +
               std::to_string(self.mesh().faceCount()) + " triangles>";
      });

  py::class_<Volume>(m, "Volume", R"doc(A scalar volume whose level sets particles can flow over.

Volume(array, spacing=(1, 1, 1), origin=(0, 0, 0), direction=None): array a C-contiguous 3-D
numeric array indexed [z, y, x] (x fastest, as NumPy stores a (Z, Y, X) array); spacing and
origin are (x, y, z) in world units; direction an optional 3x3 matrix whose columns are the world
directions of the x, y, z axes. Volume.load(path) reads NRRD, NIfTI, MetaImage, VTK, a DICOM
directory, or a headerless raw file given dims=(X, Y, Z) and dtype='u8'|'i16'|...)doc")
      .def(py::init(&volumeFromArray), py::arg("array"), py::arg("spacing") = py::none(),
           py::arg("origin") = py::none(), py::arg("direction") = py::none(), WithClassicNumbers())
      .def_static("load", &loadVolumeFile, py::arg("path"), WithClassicNumbers(),
                  ("Volume.load(path, **keywords): reads a volume file or DICOM directory. A headerless raw file\n"
                   "needs dims=(x, y, z) (dtype= is then u8 unless given). Keywords, the raw-volume job options of\n"
                   "kinvis.option_schema():\n" + keywordHelp({optionSpec("dims").group}))
                      .c_str())
      .def_property_readonly("values", &volumeValues, "Read-only (Z, Y, X) float32 view of the samples.")
      .def_property_readonly("spacing", [](const Volume& v) { return std::vector<double>(v.volume->spacing.data(), v.volume->spacing.data() + 3); }, "Voxel size (x, y, z), world units.")
      .def_property_readonly("origin", [](const Volume& v) { return std::vector<double>(v.volume->origin.data(), v.volume->origin.data() + 3); }, "World position of voxel (0, 0, 0).")
      .def_property_readonly("shape", [](const Volume& v) { return py::make_tuple(v.volume->dims.z(), v.volume->dims.y(), v.volume->dims.x()); }, "(Z, Y, X) sample counts.")
      .def_property_readonly("value_range", [](const Volume& v) { return v.volume->valueRange(); }, "(min, max) of the samples.")
      .def_property_readonly("name", [](const Volume& v) { return v.name; })
      .def("__repr__", [](const Volume& v) {
        const Vec3i d = v.volume->dims;
        return "<kinvis.Volume " + v.name + ": " + std::to_string(d.x()) + "x" + std::to_string(d.y()) + "x" +
               std::to_string(d.z()) + ">";
      });

  m.def(
      "builtin",
      [](const std::string& spec) -> py::object {
        const std::string full = spec.rfind("builtin:", 0) == 0 ? spec : "builtin:" + spec;
        const BuiltinSpec parsed = parseBuiltinSpec(full);
        if (isBuiltinVolumeName(parsed.name)) {
          ScalarVolume v;
          {
            py::gil_scoped_release release;
            v = makeBuiltinVolume(parsed);
          }
          return py::cast(Volume{std::make_shared<const ScalarVolume>(std::move(v)), full});
        }
        TriMesh mesh;
        {
          py::gil_scoped_release release;
          mesh = loadMesh(full);
        }
        return py::cast(Mesh(std::move(mesh), full));
      },
      py::arg("spec"), WithClassicNumbers(),
      R"doc(A builtin shape: a Mesh ("sphere", "torus?R=1&r=0.4", ...) or a Volume ("orbital?n=64", ...).
The spec is the command line's builtin:NAME?key=value (the "builtin:" prefix is optional).)doc");

  m.def("curvature", &curvatureOf, py::arg("mesh"), py::arg("method") = "height", py::arg("rings") = CurvatureOptions{}.rings,
        py::arg("degree") = CurvatureOptions{}.degree, WithClassicNumbers(),
        R"doc(Principal curvatures of a mesh at its vertices: (k1, k2, d1).

k1, k2: (N,) float64, 1/world units, |k1| >= |k2|, positive where convex for outward normals;
d1: (N, 3) unit first principal direction. N and the order are the vertices' as given (arrays)
or as in the file (Mesh.load), exactly as `kinvis curvature` writes them; vertices no triangle
uses are NaN. method: 'height' (height-function fit over `rings` rings, polynomial `degree`)
or 'face' (face tensors).)doc");

  m.def("set_threads", [](int n) { setThreadCount(n); }, py::arg("threads"),
        "Worker threads for simulation and curvature (0 = all cores); process-wide.");
  m.def("set_verbosity", [](int level) { log::setVerbosity(level); }, py::arg("level"),
        "Which messages the library makes for the 'kinvis' logger: 0 warnings only, 1 progress\n"
        "(default), 2 debug too. The logger's own level and handlers decide what is shown.");
}

}  // namespace kinvis::python

PYBIND11_MODULE(_kinvis, m) {
  using namespace kinvis::python;
  m.doc() = "The compiled core of the kinvis package; import kinvis instead.";
  // Bad input is a ValueError with the one line the command line prints, parameters spelled as
  // Python keywords (max_memory=) instead of options (--max-memory).
  static py::exception<kinvis::InputError> inputError(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const kinvis::ParameterError& e) {
      inputError(e.message(pythonSpelling(e.parameter())).c_str());
    } catch (const kinvis::InputError& e) {
      inputError(e.what());
    } catch (const kinvis::Interrupted&) {  // Ctrl-C: the KeyboardInterrupt is already set
      if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });
  routeLogToPython();
  bindObjects(m);
  bindOptions(m);
  bindSimulation(m);
  bindRender(m);
  bindBake(m);
}
