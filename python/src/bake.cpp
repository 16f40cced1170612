// kinvis.bake and kinvis.play: the looped, precomputed sequences of Sec. V through the library's
// bakeToDirectory and playToFiles. Their keywords are schema rows (bakeRows(), playOptionRows()),
// set through kinvis::setOption as the command line's `bake` and `play` options are.
#include <pybind11/stl.h>

#include "kinvis/api/bake_job.hpp"
#include "kinvis/api/play_job.hpp"
#include "kinvis/render/batch_control.hpp"
#include "module.hpp"

namespace kinvis::python {
namespace {

py::dict bake(py::object source, const std::string& directory, py::kwargs kwargs) {
  py::dict options = kwargs.attr("copy")();
  const JobOptions job = jobOptionsOf(options, bakeRows());
  rejectUnknown(options, "bake");
  const BakeSettings s = bakeSettings(job);
  checkBakeSettings(s);
  BakeDirWriter out(directory);  // a bad directory fails before any work
  LoadedInput input = inputOf(source, job);
  SimulationSetup setup = job.simulation;
  if (!optionGiven(job, "particles")) setup.options.particles = 0;  // chosen for play's start view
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

py::dict play(const std::string& directory, const std::string& path, py::object frames,
              py::object fps, py::object progress, py::kwargs kwargs) {
  py::dict options = kwargs.attr("copy")();
  options["frames"] = frames, options["fps"] = fps;
  const JobOptions job = jobOptionsOf(options, playOptionRows(), /*simulation=*/false);
  rejectUnknown(options, "play");
  std::shared_ptr<const BakeData> data, reference;
  {
    py::gil_scoped_release release;
    data = loadBakeShared(directory, job.play.tracks);
    if (!job.play.reference.empty())
      reference = loadBakeShared(job.play.reference, job.play.tracks);
  }
  const PlayOptions o = playOptions(job, *data);
  SignalCheck signals;
  const RunControl control = pythonControl(signals, progress);
  PlayResult r;
  {
    py::gil_scoped_release release;
    r = playToFiles(data, o, {VideoOutput{path}}, control, reference);
  }
  py::dict out(py::arg("frames") = r.frames, py::arg("draw_seconds") = r.drawSeconds,
               py::arg("gpu_bytes") = r.gpuBytes, py::arg("renderer") = r.renderer,
               py::arg("kind") = data->manifest.kind, py::arg("loop_frames") = data->frames);
  if (reference) {
    out["psnr_db_mean"] = r.psnrMean;
    out["psnr_db_worst"] = r.psnrWorst;
    out["ssim_mean"] = r.ssimMean;
  }
  return out;
}

}  // namespace

void bindBake(py::module_& m) {
  static const std::string bakeDoc =
      R"doc(Bakes a looped particle sequence (Sec. V) into `directory` for kinvis.play / `kinvis play`.

Surfaces: particle textures in an atlas with density levels; volumes: a time-compressed particle
volume; both with the looped tracks. lifetime: the longest the loop allows when not given; the
particle budget is chosen for play's start view when particles= is not given; iso=/ptf= for
volumes (default: the level set render chooses; iso="all": every value, so play can choose). The
directory appears only when complete. Returns a summary dict. The job options
(kinvis.option_schema(), checked as the command line checks them):
)doc" + keywordHelp(bakeRows());
  m.def("bake", &bake, py::arg("source"), py::arg("directory"), WithClassicNumbers(), bakeDoc.c_str());
  static const std::string playDoc =
      R"doc(Plays a bake into `path` (.mp4, .webm, .gif, .png) with no simulation.

frames: two loops when not given (one for a .png); fps: the bake's when not given; progress:
called as progress(done, total) after each frame. With reference=, the returned dict also holds
psnr_db_mean, psnr_db_worst and ssim_mean of the frames against that bake. Returns timings as a
dict. The job options (kinvis.option_schema(), checked as the command line checks them):
)doc" + keywordHelp(playOptionRows());
  m.def("play", &play, py::arg("directory"), py::arg("path"), py::arg("frames") = py::none(),
        py::arg("fps") = py::none(), py::arg("progress") = py::none(), WithClassicNumbers(), playDoc.c_str());
}

}  // namespace kinvis::python
