// kinvis study generate -o DIR: the stimuli, manifest, assignment and page of a depth study
// (Sec. VII). The whole kit is built in a temporary directory beside DIR and renamed at the end,
// so a failure or Ctrl-C never leaves a half-made study.
#ifdef KINVIS_HAVE_RENDER
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "cmd_study.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/core/rng.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/look/appearance.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/render/batch_control.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/image.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "render_job.hpp"
#include "schema_options.hpp"
#include "sim_options.hpp"

namespace kinvis::app {

namespace {

namespace fs = std::filesystem;

struct GenerateCli {
  std::string output;
  int datasets = 14;
  uint64_t seed = 1;
  std::string size = "512x512";
  double seconds = 30;
  std::string conditions = "static,kinetic";
  int participants = 22;
  double fps = 30;
  bool practice = true;
  bool force = false;
  std::string scoring = "basin";
  StudyDatasetOptions heightfield;
  int warmup = 60;
  int stepsPerFrame = 1;
  /// The shared rule options (no input: the inputs are the height fields) and the appearance
  /// options (render.style, render.scene), all set through the schema as `render` sets them.
  JobOptions sim;
};

// The manifest's "rules": the rules asked for, comma-joined, or "defaults".
std::string rulesText(const RuleSetup& rules) {
  if (!rules.enabled) return "defaults";
  std::string out;
  for (const std::string& r : *rules.enabled) out += (out.empty() ? "" : ",") + r;
  return out;
}

const std::set<std::string> kConditions = {"static", "kinetic", "particles"};

std::vector<std::string> parseConditions(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string c; std::getline(ss, c, ',');) {
    if (!kConditions.count(c))
      throw InputError(
          "--conditions", "",
          "unknown condition '" + c + "'; expected a comma list of static, kinetic, particles");
    for (const std::string& seen : out)
      if (seen == c) throw InputError("--conditions", "", "'" + c + "' is given twice");
    out.push_back(c);
  }
  if (out.empty())
    throw InputError("--conditions", "", "expected at least one of static, kinetic, particles");
  return out;
}

std::string stimulusPath(const std::string& dataset, const std::string& condition) {
  return "stimuli/" + dataset + "-" + condition + (condition == "static" ? ".png" : ".webm");
}

// The orthographic top-down view of the framing (Sec. VII: "directly above ... viewing
// downward"): eye far above the centre, so view directions are within a degree of vertical.
CameraView topDownView(const StudyFraming& f, const Box3& box) {
  const float diag = std::max(box.diagonal(), 1e-3f);
  const Vec3f eye(0.5f * float(f.xMin + f.xMax), 0.5f * float(f.yMin + f.yMax),
                  box.hi.z() + 20 * diag);
  CameraView v;
  v.width = f.width;
  v.height = f.height;
  v.eye = eye;
  Mat4f view = Mat4f::Identity();  // world axes are the view axes: right +x, up +y, back +z
  view.block<3, 1>(0, 3) = -eye;
  v.viewFromWorld = view;
  const float l = float(f.xMin) - eye.x(), r = float(f.xMax) - eye.x();
  const float b = float(f.yMin) - eye.y(), t = float(f.yMax) - eye.y();
  const float n = eye.z() - box.hi.z() - 0.05f * diag, fa = eye.z() - box.lo.z() + 0.05f * diag;
  Mat4f p = Mat4f::Identity();
  p(0, 0) = 2 / (r - l);
  p(0, 3) = -(r + l) / (r - l);
  p(1, 1) = 2 / (t - b);
  p(1, 3) = -(t + b) / (t - b);
  p(2, 2) = -2 / (fa - n);
  p(2, 3) = -(fa + n) / (fa - n);
  v.clipFromView = p;
  v.lightDirView = Vec3f(-0.35f, 0.55f, 1.0f).normalized();  // the renderer's key light, upper left
  v.lightDirWorld = v.lightDirView;
  v.worldPerPixel = float(f.yMax - f.yMin) / float(f.height);
  return v;
}

struct Styles {
  ParticleStyle particles;
  SceneSettings scene;
};

Styles parseStyles(const GenerateCli& cli) {
  Styles s;
  s.particles = cli.sim.render.style;
  s.scene.shape = s.particles.shape;
  s.scene.background = cli.sim.render.scene.background;
  s.scene.surface = cli.sim.render.scene.surface;
  return s;
}

// Renders every condition of one data set into dir/stimuli.
void renderDataset(const GenerateCli& cli, const Styles& styles, const StudyManifest& m,
                   const StudyDataset& d, uint64_t simSeed, const fs::path& dir) {
  auto domain = std::make_shared<SurfaceDomain>(loadMesh(d.spec));
  const TriMesh& mesh = domain->mesh();
  const Box3 box = domain->bounds();
  const CameraView view = topDownView(m.framing, box);
  const int frames = std::max(1, int(std::lround(m.seconds * cli.fps)));
  const std::vector<ParticleInstance> none;
  for (const std::string& condition : m.conditions) {
    checkInterrupted();
    const std::string out = (dir / stimulusPath(d.id, condition)).string();
    OffscreenRenderer renderer(view.width, view.height, condition == "particles" ? nullptr : &mesh);
    Image image;
    if (condition == "static") {
      renderer.render(view, styles.scene, none, box.diagonal(), image);
      writePng(image, out);
      continue;
    }
    SimulationSetup setup = cli.sim.simulation;
    setup.options.seed = simSeed;
    auto simulation = makeSimulation(setup, domain);
    Appearance appearance(styles.particles);
    std::vector<ParticleInstance> instances;
    const ViewInfo info{view.eye, view.lightDirWorld, view.worldPerPixel};
    auto look = [&] {
      simulation->refreshFrames();
      appearance.update(simulation->particles(), simulation->frames(), info, instances,
                        styles.particles.shape == ParticleShape::Density
                            ? simulation->neighbors().density.data()
                            : nullptr);
    };
    const int tail = styles.particles.shape == ParticleShape::Stroke
                         ? int(2 * styles.particles.strokeFrames)
                         : 0;
    for (int s = 0; s < cli.warmup; ++s) {
      simulation->step();
      if (s >= cli.warmup - tail) look();
    }
    SinkOptions options;
    options.width = view.width;
    options.height = view.height;
    options.frames = frames;
    options.fps = cli.fps;
    auto sink = makeFrameSink(out, options);
    for (int f = 0; f < frames; ++f) {
      checkInterrupted();
      if (f > 0)
        for (int s = 0; s < cli.stepsPerFrame; ++s) simulation->step();
      look();
      renderer.render(view, styles.scene, instances, box.diagonal(), image);
      sink->write(image);
    }
    sink->finish();
  }
}

// Removes a directory tree unless released (the half-made study on failure).
struct TempTree {
  fs::path path;
  bool keep = false;
  ~TempTree() {
    std::error_code ec;
    if (!keep && !path.empty()) fs::remove_all(path, ec);
  }
};

void writeText(const fs::path& path, std::string_view text) {
  writeFileAtomic(path.string(), std::string(text));
}

void runGenerate(const GenerateCli& cli) {
  // Check everything before any work.
  int width = 0, height = 0;
  parseSize(cli.size, width, height);
  if (width % 2 || height % 2)
    throw InputError(
        "--size", "",
        "the study videos (WebM VP9 yuv420p) need an even width and height, got " + cli.size);
  const std::vector<std::string> conditions = parseConditions(cli.conditions);
  const Styles styles = parseStyles(cli);
  const ScoringRule scoring = parseScoringRule(cli.scoring, "--scoring");
  const bool videos = conditions.size() > 1 || conditions[0] != "static";
  if (videos && findFfmpeg().empty())
    throw InputError("ffmpeg", "",
                     "not found on PATH; install ffmpeg (Debian: apt-get install ffmpeg) to write "
                     "the study videos");
  fs::path target = fs::absolute(cli.output).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "DIR/" names DIR
  std::error_code ec;
  if (fs::exists(target, ec)) {
    if (!fs::is_directory(target))
      throw InputError(cli.output, "", "exists and is not a directory");
    if (!fs::is_empty(target) && !cli.force)
      throw InputError(
          cli.output, "",
          "exists and is not empty; choose a new directory or add --force to replace it");
    // --force replaces an earlier study only, never an arbitrary directory.
    if (!fs::is_empty(target) && !fs::exists(target / kStudyManifestName))
      throw InputError(
          cli.output, "",
          "is not empty and holds no study.json; --force only replaces an earlier study");
    const std::string cwd = fs::current_path().lexically_normal().string() + "/";
    if (cwd.rfind(target.string() + "/", 0) == 0)
      throw InputError(cli.output, "",
                       "is the current directory or contains it; choose another directory");
  }
  if (!fs::is_directory(target.parent_path()))
    throw InputError(cli.output, "",
                     "its parent directory " + target.parent_path().string() + " does not exist");
  setThreadCount(cli.sim.threads);
  // A dry run of the rule options, so a bad --set fails before any rendering.
  {
    SimulationSetup setup = cli.sim.simulation;
    setup.options.particles = 16;
    makeSimulation(setup, std::make_shared<SurfaceDomain>(loadMesh("builtin:plane?n=4")));
  }

  StudyManifest m;
  m.seed = cli.seed;
  m.seconds = cli.seconds;
  m.conditions = conditions;
  m.framing = frameSquare(2.0, 0.02, width, height);
  m.datasetOptions = cli.heightfield;
  m.scoring = scoring;
  m.datasets = makeStudyDatasets(cli.datasets, cli.seed, cli.heightfield);
  m.practice = makePracticeDataset(cli.seed, cli.heightfield);
  m.assignment = makeAssignment(cli.participants, cli.datasets, int(conditions.size()), cli.seed);

  installInterruptHandler();
  TempTree temp{target.parent_path() /
                ("." + target.filename().string() + ".partial-" + std::to_string(getpid()))};
  fs::remove_all(temp.path, ec);
  fs::create_directories(temp.path / "stimuli");
  fs::create_directories(temp.path / "results");
  try {
    Stopwatch clock;
    std::vector<const StudyDataset*> all;
    if (cli.practice) all.push_back(&m.practice);
    for (const StudyDataset& d : m.datasets) all.push_back(&d);
    for (size_t k = 0; k < all.size(); ++k) {
      renderDataset(cli, styles, m, *all[k], Rng(cli.seed, k, 0x5133).next() >> 16, temp.path);
      char line[160];
      std::snprintf(line, sizeof line, "study: data set %s done (%zu of %zu, %.0f s)",
                    all[k]->id.c_str(), k + 1, all.size(), clock.seconds());
      log::info(line);
    }
  } catch (const Interrupted&) {
    std::fprintf(stderr, "\nkinvis: interrupted; no study written\n");
    fs::remove_all(temp.path, ec);  // std::exit runs no destructors
    std::exit(130);
  }

  nlohmann::json manifest = manifestToJson(m, stimulusPath);
  if (!cli.practice) manifest.erase("practice");
  manifest["generator"] = {{"kinvis", "study generate"},
                           {"fps", cli.fps},
                           {"warmup_steps", cli.warmup},
                           {"steps_per_frame", cli.stepsPerFrame},
                           {"particles", cli.sim.simulation.options.particles},
                           {"rules", rulesText(cli.sim.simulation.rules)},
                           {"particle_size_px", cli.sim.render.style.sizePixels},
                           {"shape", particleShapeName(cli.sim.render.style.shape)},
                           {"color", colorModesName(cli.sim.render.style.colorModes)}};
  const std::string json = manifest.dump(1);
  writeText(temp.path / kStudyManifestName, json + "\n");
  // The same manifest as a script, so index.html also works when opened straight from disk.
  writeText(temp.path / "study-data.js", "window.KINVIS_STUDY = " + json + ";\n");
  for (const StudyWebFile& f : studyWebFiles()) writeText(temp.path / f.name, f.contents);

  if (fs::exists(target)) fs::remove_all(target);
  fs::rename(temp.path, target);
  temp.keep = true;
  log::info("study written to " + target.string() +
            ": open index.html there, or run `kinvis study serve " + cli.output +
            "` to collect results");
}

}  // namespace

const std::vector<std::string>& studyAppearanceOptions() {
  static const std::vector<std::string> names{"color",      "particle_color", "shape", "particle_size",
                                              "background", "surface_color",  "gooch"};
  return names;
}

void addStudyAppearanceOptions(CLI::App& command, JobOptions& options) {
  for (const std::string& name : studyAppearanceOptions()) addSchemaOption(command, name, options);
  command.get_option("--particle-size")
      ->description("particle diameter in pixels (default " + std::to_string(int(kStudyParticleSize)) + ")");
}

void addStudyGenerateCommand(CLI::App& study) {
  auto cli = std::make_shared<GenerateCli>();
  cli->sim.simulation.options.particles = 3000;
  cli->sim.render.style.sizePixels = kStudyParticleSize;
  setOption(cli->sim, "rules", "pcd,flock,repel");  // Sec. VII: PCD following, flocking and magnetic repulsion
  CLI::App* cmd = study.add_subcommand(
      "generate",
      "make a depth study: height fields, static and kinetic stimuli, assignment, page");
  cmd->add_option("-o,--output", cli->output, "study directory to create")->required();
  cmd->add_option("--datasets", cli->datasets,
                  "height fields in the study (default 14, as in the paper)")
      ->check(CLI::Range(1, 500));
  cmd->add_option("--seed", cli->seed, "seed of the data sets, assignment and particles");
  cmd->add_option("--size", cli->size, "stimulus size WxH in pixels, even (default 512x512)");
  cmd->add_option("--seconds", cli->seconds, "viewing time per trial and video length (default 30)")
      ->check(CLI::Range(0.5, 600.0));
  cmd->add_option("--conditions", cli->conditions,
                  "comma list of static (Phong image), kinetic (particles over the Phong surface, "
                  "video), particles (particles only, video); default static,kinetic");
  cmd->add_option("--participants", cli->participants,
                  "rows of the counterbalanced assignment (default 22)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--fps", cli->fps, "video frame rate (default 30)")
      ->check(CLI::Range(1.0, 120.0));
  cmd->add_option("--practice", cli->practice,
                  "a practice data set before the trials: true|false (default true)");
  cmd->add_option("--scoring", cli->scoring,
                  "correctness rule recorded for analyze: basin, radius=R or sigma=K");
  cmd->add_flag("--force", cli->force, "replace an existing, non-empty output directory");
  cmd->add_option("--peaks", cli->heightfield.peaks,
                  "peaks per height field, the tallest included (default 3)")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--valleys", cli->heightfield.valleys, "valleys per height field (default 3)")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--height", cli->heightfield.height,
                  "height of the tallest peak on the 2x2 square (default 0.25)")
      ->check(CLI::Range(0.01, 10.0));
  cmd->add_option("--mesh-n", cli->heightfield.meshN, "mesh cells per side (default 128)")
      ->check(CLI::Range(8, 2048));
  cmd->add_option("--warmup", cli->warmup, "steps simulated before the first frame (default 60)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--steps-per-frame", cli->stepsPerFrame,
                  "simulation steps between frames (default 1)")
      ->check(CLI::Range(1, 1000));
  // The shared rule options (DESIGN.md), without the INPUT argument: the inputs are the height
  // fields.
  for (const OptionSpec& spec : optionSchema())
    if (spec.group == "Simulation" && spec.name != "seed") addSchemaOption(*cmd, spec.name, cli->sim);
  cmd->get_option("--particles")->description("particle budget (default 3000)");
  cmd->get_option("--rules")->description("exactly these rules (default pcd,flock,repel, the paper's study)");
  addStudyAppearanceOptions(*cmd, cli->sim);
  cmd->callback([cli] { runGenerate(*cli); });
}

}  // namespace kinvis::app
#endif  // KINVIS_HAVE_RENDER
