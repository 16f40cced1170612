#include "kinvis/api/option_schema.hpp"

#include <cmath>
#include <cstdio>

#include "kinvis/core/error.hpp"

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

OptionSpec exclusiveMin(OptionSpec s) {
  s.minExclusive = true;
  return s;
}

std::vector<OptionSpec> makeSchema() {
  const std::string sim = "Simulation", vol = "Volume input", ren = "Rendering", dvr = "Volume rendering",
                    tex = "Oriented surface texture (Sec. VIII)";
  return {
      // The particles (Sec. IV).
      integer("particles", sim, 1, 1e8, "",
              "particle budget (constant; default: a mean spacing of 7 px at the start view, "
              "docs/particles.md; without a view 10000)", true),
      integer("seed", sim, 0, 1.8446744073709552e19, "1",
              "random seed; the same seed gives the same run on any thread count", true),
      number("speed", sim, 0, kInf, "", "world units moved per step (default: 0.002 x bounding-box diagonal)", true),
      number("pcd", sim, 0, 1, "", "principal-curvature-direction weight k_c (Eq. 2), enables the rule", true),
      number("flock", sim, 0, 1, "", "flocking weight k_f (Eq. 3), enables the rule", true),
      text("prefer", sim, "",
           "preferred direction (Eq. 4), enables the rule: X,Y,Z:K (world) or down:K (down the view, "
           "the default direction)", true),
      number("repel", sim, 0, 1, "", "magnetic repulsion weight (Sec. IV-D), enables the rule", true),
      choice("density", sim, {"on", "off"}, "on", "density control by lifetimes: on|off", true),
      text("rules", sim, "", "exactly these rules: comma list of pcd,flock,prefer,repel,density, or none", true),
      text("set", sim, "", "a rule parameter RULE.PARAM=VALUE (e.g. density.rate=0.01); repeatable", true),
      sliders(number("lifetime", sim, 0, kInf, "400", "mean particle lifetime in steps (0 = forever)", true), 0, 3000),
      number("flock_radius", sim, 0.5, 10, "2.5", "flocking and density radius, in mean spacings", true),
      number("repel_radius", sim, 0.5, 10, "1.5", "repulsion radius, in mean spacings", true),
      integer("threads", sim, 0, 4096, "0", "worker threads (0 = all cores)"),
      // Volume inputs (Sec. IV-D's particle transfer function, docs/volumes.md).
      text("iso", vol, "", "volume: particles on these level sets, V[,V2...] (a narrow PTF), or all (a bake for play to choose)"),
      text("ptf", vol, "", "volume: particle transfer function file (Sec. IV-D, docs/volumes.md)"),
      number("scale", vol, 0.25, 16, "1", "volume: derivative kernel sigma, in voxels (default 1)"),
      text("max_memory", vol, "3G", "volume: budget for derived fields, e.g. 1.5G (default 3G)"),
      text("dims", vol, "", "raw volume: samples X,Y,Z"),
      choice("type", vol, {"u8", "i8", "u16", "i16", "u32", "i32", "f32", "f64"}, "",
             "raw volume: u8 i8 u16 i16 u32 i32 f32 f64"),
      text("spacing", vol, "", "raw volume: voxel size SX,SY,SZ (default 1,1,1)"),
      integer("header_bytes", vol, 0, 1.8446744073709552e19, "0", "raw volume: bytes to skip before the samples"),
      choice("endian", vol, {"little", "big"}, "little", "raw volume: little|big (default little)"),
      // Pictures (Sec. IV-E to IV-G).
      integer("frames", ren, 1, 1e6, "", "frames to render (default: 1 for .png, else 150)"),
      number("fps", ren, 1, 240, "30", "frames per second of the video"),
      text("size", ren, "1024x768", "image size WxH in pixels (default 1024x768)", true),
      integer("warmup", ren, 0, 1e8, "60", "steps simulated before the first frame (default 60)"),
      sliders(integer("steps_per_frame", ren, 1, 10000, "1", "simulation steps between frames (default 1)", true),
              1, 20),
      text("camera", ren, "",
           "a view (front|back|left|right|top|bottom; anterior|posterior|superior|inferior on oriented "
           "volumes) and/or az=DEG,el=DEG,dist=SCALE,fov=DEG,up=X,Y,Z or eye=X,Y,Z,target=X,Y,Z", true),
      number("orbit", ren, -kInf, kInf, "0", "degrees the camera turns about the up axis over the sequence"),
      text("color", ren, "constant",
           "particle colour modes, combined with '+': constant, lighting (Gooch warm/cool), direction "
           "(toward the viewer warmer), curvature, gradient, view (dark toward silhouettes)", true),
      number("color_smoothing", ren, 0.01, 1, "0.35",
             "weight of each frame's particle colour against the previous one, (0, 1]; 1 = no smoothing "
             "(default 0.35)", true),
      text("particle_color", ren, "", "base particle colour: #rrggbb, R,G,B or a name", true),
      choice("shape", ren, {"point", "perspective", "density", "disc", "stroke"}, "point",
             "particle shape: point, perspective, density, disc, stroke", true),
      sliders(number("particle_size", ren, 0.5, 200, "",
                     "particle diameter in pixels (world shapes: at the target); default: 0.6 x the mean "
                     "spacing when the budget is not given, else 4", true),
              0.5, 30),
      text("background", ren, "", "background colour: #rrggbb, R,G,B or a name", true),
      text("surface_color", ren, "", "surface colour: #rrggbb, R,G,B or a name", true),
      flag("gooch", ren, "Gooch warm/cool tone shading of the surface", true),
      choice("view_budget", ren, {"on", "off"}, "on",
             "zoom-aware budget (Sec. VIII): particles outside the view or on the hidden side are moved "
             "into view: on|off (default on)", true),
      text("metrics", ren, "", "write the metrics JSON of the final state (as `simulate` does)"),
      text("tf", dvr, "",
           "volume rendering transfer function: a file (docs/volumes.md) or a preset (grey, bone, tissue, "
           "hot, orbital)", true),
      number("volume_step", dvr, 0.1, 4, "1", "ray step in voxels (default 1; smaller is finer)"),
      sliders(number("volume_opacity", dvr, 0, 100, "1", "multiplies every TF opacity (default 1)"), 0, 5),
      // Sec. VIII's static oriented texture.
      choice("surface_texture", tex, {"none", "lic:pcd1", "lic:pcd2", "hatch:pcd1", "hatch:pcd2"}, "none",
             "static texture along a principal direction, fixed to the surface: none, lic:pcd1, lic:pcd2 "
             "(line integral convolution), hatch:pcd1, hatch:pcd2 (strokes)", true),
      exclusiveMin(number("texture_length", tex, 0, 1, "0.03",
                          "texture stroke length, fraction of the box diagonal (default 0.03)")),
      number("texture_density", tex, 0, 1, "0",
             "lic: fraction of white noise; hatch: fraction of the surface under strokes; in (0,1) "
             "(default 0.5 lic, 0.3 hatch)"),
      exclusiveMin(number("texture_width", tex, 0, 0.1, "0.003",
                          "hatch stroke width, fraction of the box diagonal (default 0.003)")),
      number("texture_strength", tex, 0, 1, "1",
             "how strongly the texture modulates the surface colour, 0..1 (default 1)"),
      integer("texture_size", tex, 64, 8192, "2048", "texture atlas texels per side, 64..8192 (default 2048)"),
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
    throw ParameterError(spec.name, "", shown(value) + " is out of range " + range + (integer ? " (an integer)" : ""));
  }
}

void checkOptionChoice(const OptionSpec& spec, const std::string& value) {
  std::string list;
  for (const std::string& c : spec.choices) {
    if (c == value) return;
    list += (list.empty() ? "" : ", ") + c;
  }
  throw ParameterError(spec.name, "", "'" + value + "': expected one of " + list);
}

std::pair<double, double> sliderRange(const OptionSpec& spec) {
  if (spec.sliderMin != 0 || spec.sliderMax != 0) return {spec.sliderMin, spec.sliderMax};
  return {spec.min, spec.max};
}

}  // namespace kinvis
