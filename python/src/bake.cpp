// kinvis.bake and kinvis.play: the looped, precomputed sequences of Sec. V through the library's
// bakeToDirectory and playToFiles.
#include <pybind11/stl.h>

#include "kinvis/api/bake_job.hpp"
#include "kinvis/api/play_job.hpp"
#include "kinvis/look/particle_style.hpp"
#include "kinvis/render/batch_control.hpp"
#include "module.hpp"

namespace kinvis::python {
namespace {

template <class T>
void take(py::dict& options, const char* name, T& field) {
  if (!options.contains(name)) return;
  field = options[name].cast<T>();
  PyDict_DelItemString(options.ptr(), name);
}

py::dict bake(py::object source, const std::string& directory, py::kwargs kwargs) {
  py::dict options = kwargs.attr("copy")();
  BakeSettings s;
  take(options, "loop", s.loop);
  take(options, "levels", s.levels);
  take(options, "atlas_size", s.atlasSize);
  take(options, "volume_size", s.volumeSize);
  take(options, "compression", s.compression);
  take(options, "steps_per_frame", s.stepsPerFrame);
  take(options, "warmup", s.warmup);
  take(options, "radius", s.radius);
  take(options, "voxel_radius", s.voxelRadius);
  take(options, "fps", s.fps);
  take(options, "camera", s.camera);
  take(options, "surface_texture", s.texture.spec);
  if (options.contains("lifetime")) {
    s.lifetime = options["lifetime"].cast<float>();
    PyDict_DelItemString(options.ptr(), "lifetime");
  }
  const bool budgetGiven = options.contains("particles");
  checkBakeSettings(s);
  BakeDirWriter out(directory);  // a bad directory fails before any work
  const JobOptions job = jobOptionsOf(options, simulationGroups());
  rejectUnknown(options, "bake");
  LoadedInput input = inputOf(source, job);
  SimulationSetup setup = job.simulation;
  if (!budgetGiven) setup.options.particles = 0;  // chosen for play's start view
  SignalCheck signals;
  const RunControl control = pythonControl(signals, py::none());
  BakeSummary summary;
  {
    py::gil_scoped_release release;
    summary = bakeToDirectory(s, input, setup, out, control);
  }
  return py::dict(py::arg("kind") = summary.kind, py::arg("frames") = summary.frames,
                  py::arg("particles") = summary.particles, py::arg("seconds") = summary.seconds);
}

py::dict play(const std::string& directory, const std::string& path, int frames, double fps, py::object progress,
              int width, int height, const std::string& camera, float orbit, int startFrame, float density,
              bool tracks, const std::string& shape, const std::string& color, const py::object& particleColor,
              float particleSize, const std::optional<std::string>& tf, const std::optional<std::vector<double>>& iso) {
  PlayOptions o;
  o.width = width, o.height = height, o.frames = frames, o.fps = fps, o.camera = camera, o.orbit = orbit;
  o.startFrame = startFrame;
  o.play.density = density;
  o.play.tracks = tracks;
  o.play.style.shape = parseParticleShape(shape, "shape");
  o.play.style.colorModes = parseColorModes(color, "color");
  o.play.style.sizePixels = particleSize;
  o.scene.shape = o.play.style.shape;
  if (!particleColor.is_none())
    o.play.particleColor = py::isinstance<py::str>(particleColor)
                               ? parseColor(particleColor.cast<std::string>(), "particle_color")
                               : Vec3f(particleColor.cast<std::vector<float>>().at(0),
                                       particleColor.cast<std::vector<float>>().at(1),
                                       particleColor.cast<std::vector<float>>().at(2));
  o.scene.volume.particleColor = o.play.particleColor;
  if (tf) o.tf = TransferFunction::loadOrPreset(*tf);
  std::shared_ptr<const BakeData> data;
  {
    py::gil_scoped_release release;
    data = loadBakeShared(directory, tracks);
  }
  if (iso) {
    if (!data->isVolume()) throw ParameterError("iso", "", "applies to volume bakes; " + directory + " is a surface bake");
    const auto [lo, hi] = data->volume->valueRange();
    o.play.ptf = ParticleTransferFunction::narrow(*iso, 0.02 * (double(hi) - double(lo)));
  }
  SignalCheck signals;
  const RunControl control = pythonControl(signals, progress);
  PlayResult r;
  {
    py::gil_scoped_release release;
    r = playToFiles(data, o, {VideoOutput{path, fps > 0 ? fps : data->fps}}, control);
  }
  return py::dict(py::arg("frames") = r.frames, py::arg("draw_seconds") = r.drawSeconds,
                  py::arg("gpu_bytes") = r.gpuBytes, py::arg("renderer") = r.renderer,
                  py::arg("kind") = data->manifest.kind, py::arg("loop_frames") = data->frames);
}

}  // namespace

void bindBake(py::module_& m) {
  m.def("bake", &bake, py::arg("source"), py::arg("directory"),
        R"doc(Bakes a looped particle sequence (Sec. V) into `directory` for kinvis.play / `kinvis play`.

Surfaces: particle textures in an atlas with density levels; volumes: a time-compressed particle
volume; both with the looped tracks. Keywords: loop=64, levels=3, atlas_size=1024,
volume_size=128, compression=4, steps_per_frame=1, warmup=200, radius=0.3, voxel_radius=1.2,
fps=30, lifetime (default: the longest the loop allows), camera, surface_texture; the simulation
keywords (particles: chosen for play's start view when not given); iso=/ptf= for volumes (default:
every value, so play can choose). The directory appears only when complete. Returns a summary dict.)doc");
  m.def("play", &play, py::arg("directory"), py::arg("path"), py::arg("frames") = 0, py::arg("fps") = 0.0,
        py::arg("progress") = py::none(), py::arg("width") = 1024, py::arg("height") = 768, py::arg("camera") = "",
        py::arg("orbit") = 0.0f, py::arg("start_frame") = 0, py::arg("density") = 1.0f, py::arg("tracks") = false,
        py::arg("shape") = "point", py::arg("color") = "constant", py::arg("particle_color") = py::none(),
        py::arg("particle_size") = 0.0f, py::arg("tf") = py::none(), py::arg("iso") = py::none(),
        R"doc(Plays a bake into `path` (.mp4, .webm, .gif, .png) with no simulation.

frames: 0 = two loops (one for a .png); fps: 0 = the bake's; density: fraction of the baked
particles shown (surface levels are blended); tracks=True draws the looped tracks as particles;
iso=[...] shows the particles of a volume bake only near those values. Returns timings as a dict.)doc");
}

}  // namespace kinvis::python
