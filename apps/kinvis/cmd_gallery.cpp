// kinvis gallery -o DIR: the demonstration clips of Sec. VI, each a side-by-side clip (left
// without, right with a rule or cue) with its caption and each half's metrics, plus metrics.json,
// index.html and gallery.md. Exits 1 when a clip's expected metric difference does not hold.
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "commands.hpp"
#include "gallery_clips.hpp"
#include "gallery_frame.hpp"
#include "gallery_page.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/render/batch_control.hpp"
#include "metrics_json.hpp"
#include "render_job.hpp"

namespace kinvis::app {

namespace {

namespace fs = std::filesystem;

struct GalleryCli {
  std::string dir;
  std::string size = "960x480";
  int frames = 90;
  size_t particles = 4000;
  uint64_t seed = 1;
  std::string only;
  int gifWidth = 480;
  double gifFps = 10;
};

/// One half ready to run: the gallery's defaults overridden by the half's own options.
struct HalfJob {
  JobOptions options;
  bool particles = true;
  std::string command;  ///< the `kinvis render` line that repeats it
};

/// The frames of one half and the metrics of its final state (null without particles).
struct HalfRun {
  std::vector<Image> frames;
  nlohmann::json metrics;
};

HalfJob halfJob(const GalleryHalf& half, const GalleryCli& g, int width, int height) {
  const GallerySettings settings{g.particles, g.seed, g.frames, width, height};
  HalfJob job{galleryHalfOptions(half, settings), half.particles, galleryHalfCommand(half, settings)};
  checkRenderSettings(job.options.render);
  return job;
}

HalfRun runHalf(const HalfJob& job) {
  HalfRun run;
  const int frames = job.options.frames;
  run.frames.reserve(size_t(frames));
  RunControl control;  // Ctrl-C stops the gallery between steps (the handler is installed by run)
  control.cancelled = [] { return interruptRequested(); };
  SequenceResult result = renderSequence(
      job.options.render, loadInput(job.options), job.options.simulation, frames,
      [&](const Image& image) { run.frames.push_back(image); }, control, job.particles);
  if (job.particles) {
    Simulation& sim = *result.simulation;
    run.metrics = metricsJson(measure(sim), sim, result.stepSeconds);
    // World -y is down the screen with the default camera (up = +y): the water clip's measure.
    run.metrics["downward_flow"] = meanDirectionAlong(sim.particles(), Vec3f(0, -1, 0));
  }
  return run;
}

GalleryHalfText halfText(const GalleryHalf& half, const nlohmann::json& metrics,
                         const GalleryResult& r) {
  GalleryHalfText text{half.label, {}};
  if (!metrics.is_object()) {
    text.items.push_back({"no particles", 0});
    return text;
  }
  for (const auto& [key, label] : galleryMetricLabels()) {
    char value[32];
    std::snprintf(value, sizeof value, " %.2f", metrics.at(key).get<double>());
    const bool checked = r.checked && key == r.clip->metric;
    text.items.push_back({label + value, checked ? (r.held ? 1 : 2) : 0});
  }
  return text;
}

std::vector<const GalleryClip*> selectClips(const std::string& only) {
  std::vector<const GalleryClip*> selected;
  std::string names;
  for (const GalleryClip& c : galleryClips()) names += (names.empty() ? "" : ", ") + c.name;
  if (only.empty()) {
    for (const GalleryClip& c : galleryClips()) selected.push_back(&c);
    return selected;
  }
  std::stringstream ss(only);
  for (std::string name; std::getline(ss, name, ',');) {
    const GalleryClip* found = nullptr;
    for (const GalleryClip& c : galleryClips())
      if (c.name == name) found = &c;
    if (!found) throw InputError("--only", "", "no clip '" + name + "'; the clips are " + names);
    selected.push_back(found);
  }
  if (selected.empty()) throw InputError("--only", "", "no clip named; the clips are " + names);
  return selected;
}

void makeOutputDir(const std::string& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw InputError(
        "-o", "",
        "cannot create the directory '" + dir + "'" + (error ? ": " + error.message() : ""));
  AtomicFile probe((fs::path(dir) / "metrics.json").string());  // throws when not writable
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return text;
}

/// Renders one clip's halves, checks its metric and writes NAME.mp4 and NAME.gif.
GalleryResult renderClip(const GalleryClip& clip, const GalleryCli& g,
                         const GalleryLayout& layout) {
  GalleryResult r;
  r.clip = &clip;
  const HalfJob leftJob = halfJob(clip.left, g, layout.leftWidth, layout.halfHeight);
  const HalfJob rightJob = halfJob(clip.right, g, layout.rightWidth, layout.halfHeight);
  r.leftCommand = leftJob.command, r.rightCommand = rightJob.command;
  log::info("gallery: " + clip.name + ": rendering");
  const HalfRun left = runHalf(leftJob);
  const HalfRun right = runHalf(rightJob);
  r.left = left.metrics, r.right = right.metrics;
  checkGalleryResult(r);

  std::vector<std::unique_ptr<FrameSink>> sinks;
  for (const char* ext : {".mp4", ".gif"}) {
    SinkOptions options;
    options.width = layout.width, options.height = layout.height, options.frames = g.frames;
    if (std::string(ext) == ".gif") options.gifFps = g.gifFps, options.gifWidth = g.gifWidth;
    sinks.push_back(makeFrameSink((fs::path(g.dir) / (clip.name + ext)).string(), options));
  }
  GalleryFrame frame(layout, clip.caption, halfText(clip.left, r.left, r),
                     halfText(clip.right, r.right, r));
  for (int f = 0; f < g.frames; ++f) {
    checkInterrupted();
    const Image& image = frame.compose(left.frames[size_t(f)], right.frames[size_t(f)]);
    for (auto& sink : sinks) sink->write(image);
  }
  for (auto& sink : sinks) sink->finish();
  log::info("gallery: " + clip.name + ": " +
            (r.checked ? (r.held ? "held: " : "FAILED: ") + r.verdict
                       : std::string("shown, not checked")));
  return r;
}

void runGallery(const GalleryCli& g) {
  Stopwatch clock;
  int width = 0, height = 0;
  parseSize(g.size, width, height);
  const GalleryLayout layout = GalleryLayout::of(width, height);
  const std::vector<const GalleryClip*> clips = selectClips(g.only);
  if (findFfmpeg().empty())
    throw InputError("ffmpeg", "",
                     "not found on PATH; install ffmpeg (Debian: apt-get install ffmpeg)");
  makeOutputDir(g.dir);
  for (const GalleryClip* clip : clips) {  // a bad entry in the table fails before any work
    halfJob(clip->left, g, layout.leftWidth, layout.halfHeight);
    halfJob(clip->right, g, layout.rightWidth, layout.halfHeight);
  }
  for (const char* ext : {".mp4", ".gif"})  // odd sizes and the like fail before any work
    makeFrameSink((fs::path(g.dir) / (std::string("probe") + ext)).string(),
                  SinkOptions{width, height, g.frames, 30, g.gifFps, g.gifWidth});

  GalleryRun run;
  run.command = "kinvis gallery -o " + g.dir + " --size " + g.size + " --frames " +
                std::to_string(g.frames) + " --particles " + std::to_string(g.particles) +
                (g.only.empty() ? "" : " --only " + g.only);
  run.date = utcNow();
  run.settings = {{"size", g.size}, {"frames", g.frames},      {"particles", g.particles},
                  {"seed", g.seed}, {"gif_width", g.gifWidth}, {"gif_fps", g.gifFps}};
  installInterruptHandler();
  std::vector<GalleryResult> results;
  try {
    for (const GalleryClip* clip : clips) results.push_back(renderClip(*clip, g, layout));
  } catch (const Interrupted&) {
    std::fprintf(stderr,
                 "\nkinvis: interrupted; the clips finished so far are kept, no pages written\n");
    std::exit(130);
  }
  run.seconds = clock.seconds();
  const fs::path dir(g.dir);
  writeFileAtomic((dir / "metrics.json").string(), galleryMetricsJson(results, run).dump(2) + "\n");
  writeFileAtomic((dir / "index.html").string(), galleryHtml(results, run));
  writeFileAtomic((dir / "gallery.md").string(), galleryMarkdown(results, run));
  char line[128];
  std::snprintf(line, sizeof line, "gallery: %zu clips in %.1f s", results.size(), run.seconds);
  log::info(line);
  bool failed = false;
  for (const GalleryResult& r : results)
    if (!r.held) {
      std::fprintf(stderr, "kinvis: gallery check failed: %s: %s\n", r.clip->name.c_str(),
                   r.verdict.c_str());
      failed = true;
    }
  if (failed) std::exit(1);
}

std::string galleryHelp() {
  std::string help =
      "render the demonstration clips of Sec. VI side by side (left without, right "
      "with) to DIR with metrics.json, index.html and gallery.md; clips:";
  for (const GalleryClip& c : galleryClips()) help += " " + c.name;
  for (const std::string& m : galleryMissingClips()) help += ". Not yet: " + m;
  return help;
}

}  // namespace

void addGalleryCommand(CLI::App& app) {
  auto g = std::make_shared<GalleryCli>();
  CLI::App* cmd = app.add_subcommand("gallery", galleryHelp());
  cmd->add_option("-o,--output", g->dir, "output directory (created if missing)")->required();
  cmd->add_option("--size", g->size,
                  "whole clip frame WxH in pixels, both halves and the text (default 960x480)");
  cmd->add_option("--frames", g->frames,
                  "frames per clip (default 90; at least 3, so the GIF keeps one)")
      ->check(CLI::Range(3, 100000));
  cmd->add_option("--particles", g->particles, "particle budget of every half (default 4000)")
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", g->seed, "random seed of every half (both halves start alike)");
  cmd->add_option("--only", g->only, "only these clips, NAME[,NAME...]");
  cmd->add_option("--gif-width", g->gifWidth, "GIF width in pixels (default 480)")
      ->check(CLI::Range(16, 4096));
  cmd->add_option("--gif-fps", g->gifFps, "GIF frame rate (default 10)")
      ->check(CLI::Range(1.0, 60.0));
  cmd->callback([g] { runGallery(*g); });
}

}  // namespace kinvis::app
