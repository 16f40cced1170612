#include "kinvis/api/option_schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "kinvis/api/job_options.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/look/particle_style.hpp"
#include "kinvis/volume/transfer_function.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

OptionSpec number(std::string name, std::string group, double min, double max, std::string def, std::string doc,
                  bool live = false) {
  OptionSpec s;
  s.name = std::move(name), s.group = std::move(group), s.kind = OptionKind::Number;
  s.min = min, s.max = max, s.defaultText = std::move(def), s.doc = std::move(doc), s.live = live;
  return s;
}

OptionSpec integer(std::string name, std::string group, double min, double max, std::string def, std::string doc,
                   bool live = false) {
  OptionSpec s = number(std::move(name), std::move(group), min, max, std::move(def), std::move(doc), live);
  s.kind = OptionKind::Integer;
  return s;
}

OptionSpec text(std::string name, std::string group, std::string def, std::string doc, bool live = false) {
  OptionSpec s;
  s.name = std::move(name), s.group = std::move(group), s.defaultText = std::move(def), s.doc = std::move(doc);
  s.live = live;
  return s;
}

OptionSpec choice(std::string name, std::string group, std::vector<std::string> choices, std::string def,
                  std::string doc, bool live = false) {
  OptionSpec s = text(std::move(name), std::move(group), std::move(def), std::move(doc), live);
  s.kind = OptionKind::Choice;
  s.choices = std::move(choices);
  return s;
}

OptionSpec flag(std::string name, std::string group, std::string doc, bool live = false) {
  OptionSpec s = text(std::move(name), std::move(group), "false", std::move(doc), live);
  s.kind = OptionKind::Flag;
  return s;
}

OptionSpec sliders(OptionSpec s, double lo, double hi) {
  s.sliderMin = lo, s.sliderMax = hi;
  return s;
}

using J = JobOptions;

OptionSpec to(OptionSpec s, OptionApply apply) {
  s.apply = apply;
  return s;
}

OptionSpec repeatable(OptionSpec s, void (*clear)(JobOptions&)) {
  s.repeatable = true, s.clear = clear;
  return s;
}

// An Integer option's value: exact from the text when it is plain digits (seeds use all 64 bits).
uint64_t integerOf(const std::string& text, double number) {
  uint64_t value = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  return r.ec == std::errc() && r.ptr == text.data() + text.size() ? value : uint64_t(number);
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

OptionSpec exclusiveMin(OptionSpec s) {
  s.minExclusive = true;
  return s;
}

OptionSpec spelled(OptionSpec s, std::string spelling) {
  s.spelling = std::move(spelling);
  return s;
}

OptionSpec keyword(OptionSpec s, std::string pythonKeyword) {
  s.keyword = std::move(pythonKeyword);
  return s;
}

OptionSpec elsewhere(OptionSpec s, std::string pythonCall) {
  s.pythonElsewhere = std::move(pythonCall);
  return s;
}

// A text of integer parts joined by 'x', each in [min, max].
OptionSpec parts(OptionSpec s, double min, double max, std::string pythonKeywords) {
  s.min = min, s.max = max, s.keyword = std::move(pythonKeywords);
  return s;
}

std::vector<OptionSpec> makeSchema() {
  const std::string sim = "Simulation", vol = "Volume input", raw = "Raw volume input", ren = "Rendering",
                    dvr = "Volume rendering",
                    tex = "Oriented surface texture (Sec. VIII)", bake = "Bake", play = "Playback";
  return {
      // The particles (Sec. IV).
      to(integer("particles", sim, 1, 1e8, "",
              "particle budget (constant; default: a mean spacing of 7 px at the start view, "
              "docs/particles.md; without a view 10000)", true),
         [](J& j, const std::string&, double v) { j.simulation.options.particles = size_t(v); }),
      to(integer("seed", sim, 0, 1.8446744073709552e19, "1",
              "random seed; the same seed gives the same run on any thread count", true),
         [](J& j, const std::string& t, double v) { j.simulation.options.seed = integerOf(t, v); }),
      to(number("speed", sim, 0, kInf, "", "world units moved per step (default: 0.002 x bounding-box diagonal)", true),
         [](J& j, const std::string&, double v) { j.simulation.options.speed = float(v); }),
      to(number("pcd", sim, 0, 1, "", "principal-curvature-direction weight k_c (Eq. 2), enables the rule", true),
         [](J& j, const std::string&, double v) { j.simulation.rules.pcd = float(v); }),
      to(number("flock", sim, 0, 1, "", "flocking weight k_f (Eq. 3), enables the rule", true),
         [](J& j, const std::string&, double v) { j.simulation.rules.flock = float(v); }),
      to(text("prefer", sim, "",
           "preferred direction (Eq. 4), enables the rule: X,Y,Z:K (world) or down:K (down the view, "
           "the default direction)", true),
         [](J& j, const std::string& t, double) {
           if (!t.empty()) j.simulation.rules.prefer = parsePrefer(t);
         }),
      to(number("repel", sim, 0, 1, "", "magnetic repulsion weight (Sec. IV-D), enables the rule", true),
         [](J& j, const std::string&, double v) { j.simulation.rules.repel = float(v); }),
      to(choice("density", sim, {"on", "off"}, "on", "density control by lifetimes: on|off", true),
         [](J& j, const std::string& t, double) { j.simulation.rules.density = t == "on"; }),
      to(text("rules", sim, "", "exactly these rules: comma list of pcd,flock,prefer,repel,density, or none", true),
         [](J& j, const std::string& t, double) {
           if (!t.empty()) j.simulation.rules.enabled = splitList(t);
         }),
      repeatable(to(keyword(text("set", sim, "", "a rule parameter RULE.PARAM=VALUE (e.g. density.rate=0.01); repeatable", true), "parameters"),
         [](J& j, const std::string& t, double) { j.simulation.rules.parameters.push_back(parseRuleAssignment(t)); }),
                 [](J& j) { j.simulation.rules.parameters.clear(); }),
      to(sliders(number("lifetime", sim, 0, kInf, "400", "mean particle lifetime in steps (0 = forever)", true), 0, 3000),
         [](J& j, const std::string&, double v) { j.simulation.options.lifetime = float(v); }),
      to(number("flock_radius", sim, 0.5, 10, "2.5", "flocking and density radius, in mean spacings", true),
         [](J& j, const std::string&, double v) { j.simulation.options.flockRadius = float(v); }),
      to(number("repel_radius", sim, 0.5, 10, "1.5", "repulsion radius, in mean spacings", true),
         [](J& j, const std::string&, double v) { j.simulation.options.repelRadius = float(v); }),
      to(elsewhere(integer("threads", sim, 0, 4096, "0", "worker threads (0 = all cores)"), "kinvis.set_threads()"),
         [](J& j, const std::string&, double v) { j.threads = int(v); }),
      // Volume inputs (Sec. IV-D's particle transfer function, docs/volumes.md).
      to(text("iso", vol, "",
              "volume: particles on these level sets, V[,V2...] (a narrow PTF), or all (a bake for play to "
              "choose among)"),
         [](J& j, const std::string& t, double) {
           j.levels.allLevelSets = t == "all";
           j.levels.isovalues = j.levels.allLevelSets ? std::vector<double>{} : parseIsovalues(t);
         }),
      to(text("ptf", vol, "", "volume: particle transfer function file (Sec. IV-D, docs/volumes.md)"),
         [](J& j, const std::string& t, double) { j.levels.ptfFile = t; }),
      to(number("scale", vol, 0.25, 16, "1", "volume: derivative kernel sigma, in voxels (default 1)"),
         [](J& j, const std::string&, double v) { j.levels.scale = float(v); }),
      to(text("max_memory", vol, "3G", "volume: budget for derived fields, e.g. 1.5G (default 3G)"),
         [](J& j, const std::string& t, double) { j.levels.maxMemoryBytes = parseByteSize(t, "max_memory"); }),
      to(text("dims", raw, "", "raw volume: samples X,Y,Z"),
         [](J& j, const std::string& t, double) { j.raw.dims = t; }),
      to(keyword(choice("type", raw, rawSampleTypeNames(), "",
                        "raw volume: u8 i8 u16 i16 u32 i32 f32 f64 (or uint8 ... float64, as kinvis info prints them)"),
                 "dtype"),
         [](J& j, const std::string& t, double) { j.raw.type = t; }),
      to(text("spacing", raw, "", "raw volume: voxel size SX,SY,SZ (default 1,1,1)"),
         [](J& j, const std::string& t, double) { j.raw.spacing = t; }),
      to(integer("header_bytes", raw, 0, 1.8446744073709552e19, "0", "raw volume: bytes to skip before the samples"),
         [](J& j, const std::string& t, double v) { j.raw.headerBytes = size_t(integerOf(t, v)); }),
      to(choice("endian", raw, {"little", "big"}, "little", "raw volume: little|big (default little)"),
         [](J& j, const std::string& t, double) { j.raw.endian = t; }),
      // Pictures (Sec. IV-E to IV-G).
      to(integer("frames", ren, 1, 1e6, "", "frames to render (default: 1 for .png, else 150; play: two loops)"),
         [](J& j, const std::string&, double v) { j.frames = int(v); }),
      to(number("fps", ren, 1, 240, "30", "frames per second of the video (bake: the rate stored for play)"),
         [](J& j, const std::string&, double v) { j.fps = v; }),
      to(parts(text("size", ren, "1024x768", "image size WxH in pixels, 8..8192 each (default 1024x768)", true), 8,
               8192, "width,height"),
         [](J& j, const std::string& t, double) { parseSize(t, j.render.width, j.render.height); }),
      to(integer("warmup", ren, 0, 1e8, "60", "steps simulated before the first frame (default 60)"),
         [](J& j, const std::string&, double v) { j.render.warmup = int(v); }),
      to(sliders(integer("steps_per_frame", ren, 1, 10000, "1", "simulation steps between frames (default 1)", true),
              1, 20),
         [](J& j, const std::string&, double v) { j.render.stepsPerFrame = int(v); }),
      to(text("camera", ren, "",
           "a view (front|back|left|right|top|bottom; anterior|posterior|superior|inferior on oriented "
           "volumes) and/or az=DEG,el=DEG,dist=SCALE,fov=DEG,up=X,Y,Z or eye=X,Y,Z,target=X,Y,Z", true),
         [](J& j, const std::string& t, double) { j.render.camera = t; }),
      to(number("orbit", ren, -kInf, kInf, "0", "degrees the camera turns about the up axis over the sequence"),
         [](J& j, const std::string&, double v) { j.render.orbit = float(v); }),
      to(text("color", ren, "constant",
           "particle colour modes, combined with '+': constant, lighting (Gooch warm/cool), direction "
           "(toward the viewer warmer), curvature, gradient, view (dark toward silhouettes)", true),
         [](J& j, const std::string& t, double) { j.render.style.colorModes = parseColorModes(t, "color"); }),
      to(number("color_smoothing", ren, 0.01, 1, "0.35",
             "weight of each frame's particle colour against the previous one, (0, 1]; 1 = no smoothing "
             "(default 0.35)", true),
         [](J& j, const std::string&, double v) { j.render.style.colorBlend = float(v); }),
      to(text("particle_color", ren, "", "base particle colour: #rrggbb, R,G,B or a name", true),
         [](J& j, const std::string& t, double) {
           if (!t.empty()) j.render.style.color = parseColor(t, "particle_color");
         }),
      to(choice("shape", ren, {"point", "perspective", "density", "disc", "stroke"}, "point",
             "particle shape: point, perspective, density, disc, stroke", true),
         [](J& j, const std::string& t, double) { j.render.style.shape = j.render.scene.shape = parseParticleShape(t, "shape"); }),
      to(sliders(number("particle_size", ren, 0.5, 200, "",
                     "particle diameter in pixels (world shapes: at the target); default: 0.6 x the mean "
                     "spacing when the budget is not given, else 4; play: the bake's", true),
              0.5, 30),
         [](J& j, const std::string&, double v) { j.render.style.sizePixels = float(v); }),
      to(text("background", ren, "", "background colour: #rrggbb, R,G,B or a name", true),
         [](J& j, const std::string& t, double) {
           if (!t.empty()) j.render.scene.background = parseColor(t, "background");
         }),
      to(text("surface_color", ren, "", "surface colour: #rrggbb, R,G,B or a name", true),
         [](J& j, const std::string& t, double) {
           if (!t.empty()) j.render.scene.surface.color = parseColor(t, "surface_color");
         }),
      to(flag("gooch", ren, "Gooch warm/cool tone shading of the surface", true),
         [](J& j, const std::string&, double v) { j.render.scene.surface.gooch = v != 0; }),
      to(choice("view_budget", ren, {"on", "off"}, "on",
             "zoom-aware budget (Sec. VIII): particles outside the view or on the hidden side are moved "
             "into view: on|off (default on)", true),
         [](J& j, const std::string& t, double) { j.render.viewBudget = t == "on"; }),
      to(elsewhere(text("metrics", ren, "", "write the metrics JSON of the final state (as `simulate` does)"),
                   "Simulation.metrics()"),
         [](J& j, const std::string& t, double) { j.metrics = t; }),
      to(text("tf", dvr, "",
           "volume rendering transfer function: a file (docs/volumes.md) or a preset (grey, bone, tissue, "
           "hot, orbital)", true),
         [](J& j, const std::string& t, double) {
           j.tf = t;
           j.render.tf = t.empty() ? std::nullopt : std::optional(TransferFunction::loadOrPreset(t));
         }),
      to(sliders(number("volume_step", dvr, 0.1, 8, "1", "ray step in voxels (default 1; smaller is finer)"), 0.1, 4),
         [](J& j, const std::string&, double v) { j.render.scene.volume.stepVoxels = float(v); }),
      to(sliders(number("volume_opacity", dvr, 0, 100, "1", "multiplies every TF opacity (default 1)"), 0, 5),
         [](J& j, const std::string&, double v) { j.render.scene.volume.opacityScale = float(v); }),
      // Sec. VIII's static oriented texture.
      to(choice("surface_texture", tex, {"none", "lic:pcd1", "lic:pcd2", "hatch:pcd1", "hatch:pcd2"}, "none",
             "static texture along a principal direction, fixed to the surface: none, lic:pcd1, lic:pcd2 "
             "(line integral convolution), hatch:pcd1, hatch:pcd2 (strokes)", true),
         [](J& j, const std::string& t, double) { j.render.texture.spec = t; }),
      to(exclusiveMin(number("texture_length", tex, 0, 1, "0.03",
                          "texture stroke length, fraction of the box diagonal (default 0.03)")),
         [](J& j, const std::string&, double v) { j.render.texture.length = float(v); }),
      to(number("texture_density", tex, 0, 1, "0",
             "lic: fraction of white noise; hatch: fraction of the surface under strokes; in (0,1) "
             "(default 0.5 lic, 0.3 hatch)"),
         [](J& j, const std::string&, double v) { j.render.texture.density = float(v); }),
      to(exclusiveMin(number("texture_width", tex, 0, 0.1, "0.003",
                          "hatch stroke width, fraction of the box diagonal (default 0.003)")),
         [](J& j, const std::string&, double v) { j.render.texture.width = float(v); }),
      to(number("texture_strength", tex, 0, 1, "1",
             "how strongly the texture modulates the surface colour, 0..1 (default 1)"),
         [](J& j, const std::string&, double v) { j.render.texture.strength = float(v); }),
      to(integer("texture_size", tex, 64, 8192, "2048", "texture atlas texels per side, 64..8192 (default 2048)"),
         [](J& j, const std::string&, double v) { j.render.texture.size = int(v); }),
      // Sec. V: a looped sequence baked once (`bake`; with camera, fps, lifetime and the texture
      // above) ...
      to(integer("loop", bake, 4, 4096, "64", "loop length in frames (particle lifetimes are kept shorter)"),
         [](J& j, const std::string&, double v) { j.bake.loop = int(v); }),
      to(integer("levels", bake, 1, 8, "3", "surface: density levels, each half the particles of the one before"),
         [](J& j, const std::string&, double v) { j.bake.levels = int(v); }),
      to(integer("atlas_size", bake, 64, 8192, "1024", "surface: texture atlas side, texels"),
         [](J& j, const std::string&, double v) { j.bake.atlasSize = int(v); }),
      to(integer("volume_size", bake, 8, 512, "128", "volume: longest side of the particle volume, voxels"),
         [](J& j, const std::string&, double v) { j.bake.volumeSize = int(v); }),
      to(integer("compression", bake, 1, 8, "4", "volume: temporal compression 1, 2, 4 or 8"),
         [](J& j, const std::string&, double v) { j.bake.compression = int(v); }),
      to(spelled(integer("bake_steps_per_frame", bake, 1, 100, "1", "simulation steps between frames"), "steps_per_frame"),
         [](J& j, const std::string&, double v) { j.bake.stepsPerFrame = int(v); }),
      to(spelled(integer("bake_warmup", bake, 0, 100000, "200", "steps simulated before the loop window"), "warmup"),
         [](J& j, const std::string&, double v) { j.bake.warmup = int(v); }),
      to(number("radius", bake, 0.01, 5, "0.3", "surface: particle disc radius, in mean particle spacings"),
         [](J& j, const std::string&, double v) { j.bake.radius = float(v); }),
      to(number("voxel_radius", bake, 0.3, 8, "1.2", "volume: particle ball radius, in particle-volume voxels"),
         [](J& j, const std::string&, double v) { j.bake.voxelRadius = float(v); }),
      // ... and played with no simulation (`play`; with render's look, scene and view rows).
      to(integer("start_frame", play, 0, 1e9, "0", "loop frame of the first output frame"),
         [](J& j, const std::string&, double v) { j.play.startFrame = int(v); }),
      to(spelled(number("play_fps", play, 1, 240, "", "frames per second (default: the bake's)"), "fps"),
         [](J& j, const std::string&, double v) { j.play.fps = v; }),
      to(spelled(number("play_density", play, 0, 1, "1", "fraction of the baked particles shown (blends density levels)"),
                 "density"),
         [](J& j, const std::string&, double v) { j.play.density = float(v); }),
      to(flag("tracks", play, "draw the looped tracks as particles instead of the textures"),
         [](J& j, const std::string&, double v) { j.play.tracks = v != 0; }),
      to(text("reference", play, "",
              "a bake to play too (e.g. the uncompressed one): the PSNR and SSIM of every frame against it "
              "go into the metrics"),
         [](J& j, const std::string& t, double) { j.play.reference = t; }),
      to(elsewhere(spelled(text("play_metrics", play, "", "write playback timings (frames/s, GPU bytes) as JSON"),
                           "metrics"),
                   "kinvis.play()"),
         [](J& j, const std::string& t, double) { j.play.metrics = t; }),
  };
}

std::string shown(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

}  // namespace

const std::vector<OptionSpec>& optionSchema() {
  static const std::vector<OptionSpec> schema = makeSchema();
  return schema;
}

const OptionSpec* findOptionSpec(const std::string& name) {
  for (const OptionSpec& s : optionSchema())
    if (s.name == name) return &s;
  return nullptr;
}

const OptionSpec& optionSpec(const std::string& name) {
  const OptionSpec* s = findOptionSpec(name);
  KINVIS_CHECK(s != nullptr, "no option '" + name + "' in the schema");
  return *s;
}

void checkOptionValue(const OptionSpec& spec, double value) {
  const bool integer = spec.kind == OptionKind::Integer;
  const bool below = spec.minExclusive ? !(value > spec.min) : !(value >= spec.min);
  if (!std::isfinite(value) || below || !(value <= spec.max) || (integer && value != std::floor(value))) {
    const std::string range = std::string(spec.minExclusive ? "(" : "[") + shown(spec.min) + ", " + shown(spec.max) + "]";
    throw ParameterError(parameterName(spec), "", shown(value) + " is out of range " + range + (integer ? " (an integer)" : ""));
  }
}

void checkOptionChoice(const OptionSpec& spec, const std::string& value) {
  std::string list;
  for (const std::string& c : spec.choices) {
    if (c == value) return;
    list += (list.empty() ? "" : ", ") + c;
  }
  throw ParameterError(parameterName(spec), "", "'" + value + "': expected one of " + list);
}

std::vector<std::string> pythonKeywords(const OptionSpec& spec) {
  if (!spec.pythonElsewhere.empty()) return {};
  if (spec.keyword.empty()) return {parameterName(spec)};
  std::vector<std::string> out;
  std::stringstream ss(spec.keyword);
  for (std::string k; std::getline(ss, k, ',');) out.push_back(k);
  return out;
}

const std::string& parameterName(const OptionSpec& spec) { return spec.spelling.empty() ? spec.name : spec.spelling; }

std::vector<const OptionSpec*> optionRows(const std::vector<std::string>& groups, const std::vector<std::string>& skip,
                                          const std::vector<std::string>& more) {
  std::vector<const OptionSpec*> out;
  const auto in = [](const std::vector<std::string>& list, const std::string& s) {
    return std::find(list.begin(), list.end(), s) != list.end();
  };
  for (const OptionSpec& spec : optionSchema())
    if (in(groups, spec.group) && !in(skip, spec.name)) out.push_back(&spec);
  for (const std::string& name : more) out.push_back(&optionSpec(name));
  return out;
}

const std::vector<const OptionSpec*>& bakeOptionRows() {
  static const std::vector<const OptionSpec*> rows =
      optionRows({optionSpec("loop").group, optionSpec("surface_texture").group}, {"texture_size"}, {"camera", "fps"});
  return rows;
}

const std::vector<const OptionSpec*>& playOptionRows() {
  static const std::vector<const OptionSpec*> rows =
      optionRows({optionSpec("tracks").group}, {},
                 {"frames", "size", "camera", "orbit", "particle_color", "shape", "color", "particle_size", "background",
                  "surface_color", "gooch", "tf", "volume_step", "volume_opacity", "iso", "ptf"});
  return rows;
}

std::pair<double, double> sliderRange(const OptionSpec& spec) {
  if (spec.sliderMin != 0 || spec.sliderMax != 0) return {spec.sliderMin, spec.sliderMax};
  return {spec.min, spec.max};
}

}  // namespace kinvis
