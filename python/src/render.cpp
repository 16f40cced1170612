// kinvis.render and kinvis.render_video: the library's batch rendering (renderSequence,
// renderToFiles) with the GIL released, progress reported to Python, and Ctrl-C honoured.
#include <pybind11/stl.h>

#include "kinvis/render/batch_control.hpp"
#include "module.hpp"

namespace kinvis::python {

const std::vector<std::string>& renderSkips() {
  static const std::vector<std::string> skips{"fps"};  // render() makes no video
  return skips;
}

RenderJob renderJobOf(py::handle source, py::dict& options, const char* function) {
  const bool budgetGiven = options.contains("particles");
  const bool video = std::string(function) == "render_video";
  const JobOptions given = jobOptionsOf(options, renderGroups(), video ? std::vector<std::string>{} : renderSkips());
  rejectUnknown(options, function);
  RenderJob job{inputOf(source, given), given.simulation, given.render, given.frames, given.fps};
  if (!budgetGiven) job.setup.options.particles = 0;  // from the view, as `kinvis render`
  if (job.frames == 0) job.frames = video ? 150 : 1;  // frames=None: by the output, as `kinvis render`
  checkRenderSettings(job.settings);
  return job;
}

namespace {

py::array_t<uint8_t> rgba(const Image& image) {
  py::array_t<uint8_t> out({py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(4)});
  uint8_t* p = out.mutable_data();
  const size_t n = size_t(image.width) * size_t(image.height);
  for (size_t i = 0; i < n; ++i) {
    p[4 * i] = image.rgb[3 * i], p[4 * i + 1] = image.rgb[3 * i + 1], p[4 * i + 2] = image.rgb[3 * i + 2];
    p[4 * i + 3] = 255;
  }
  return out;
}

py::array_t<uint8_t> renderFrames(py::object source, py::object frames, py::kwargs kwargs) {
  py::dict options = kwargs.attr("copy")();
  const bool particles = options.contains("draw_particles") ? options["draw_particles"].cast<bool>() : true;
  if (options.contains("draw_particles")) PyDict_DelItemString(options.ptr(), "draw_particles");
  options["frames"] = frames;
  const RenderJob job = renderJobOf(source, options, "render");
  SignalCheck signals;
  const RunControl control = pythonControl(signals, py::none());
  Image last;
  {
    py::gil_scoped_release release;
    renderSequence(job.settings, job.input, job.setup, job.frames, [&](const Image& image) { last = image; }, control,
                   particles);
  }
  return rgba(last);
}

void renderVideo(py::object source, const std::string& path, py::object frames, py::object fps, py::object progress,
                 py::kwargs kwargs) {
  py::dict options = kwargs.attr("copy")();
  options["frames"] = frames, options["fps"] = fps;
  const RenderJob job = renderJobOf(source, options, "render_video");
  SignalCheck signals;
  const RunControl control = pythonControl(signals, progress);
  py::gil_scoped_release release;
  renderToFiles(job.settings, job.input, job.setup, job.frames, {VideoOutput{path, job.fps}}, control);
}

}  // namespace

void bindRender(py::module_& m) {
  static const std::string renderDoc =
      R"doc(Simulates and renders; returns the last frame as an (height, width, 4) uint8 RGBA array.

source: a Mesh, a Volume, or a path / builtin:NAME string. frames: frames rendered (the
simulation runs warmup steps first, then steps_per_frame between frames); the particle budget is
chosen from the view when particles= is not given. draw_particles=False draws the scene alone;
down=(x, y, z) and owned_box=(lo, hi) as for Simulation. Needs OpenGL (headless EGL); runs with
the GIL released. The job options (kinvis.option_schema(), checked as the command line checks them):
)doc" + keywordHelp(renderGroups(), renderSkips());
  m.def("render", &renderFrames, py::arg("source"), py::arg("frames") = 1, WithClassicNumbers(), renderDoc.c_str());
  static const std::string videoDoc =
      R"doc(Simulates and renders `frames` frames into `path` (.mp4, .webm, .gif, .png, or a %04d.png pattern).

progress: called as progress(done, total) after each frame. The file appears only when complete:
an error or Ctrl-C (KeyboardInterrupt) leaves nothing at `path`. Keywords as for render(), with fps=:
)doc" + keywordHelp(renderGroups());
  m.def("render_video", &renderVideo, py::arg("source"), py::arg("path"), py::arg("frames") = 150,
        py::arg("fps") = 30.0, py::arg("progress") = py::none(), WithClassicNumbers(), videoDoc.c_str());
}

}  // namespace kinvis::python
