// The table of Sec. VI's demonstration clips. Every half colours particles by direction
// (Sec. IV-E) unless its options say otherwise; the gallery adds particles, seed, frames, size.
#include "gallery_clips.hpp"

#include "kinvis/core/error.hpp"

namespace kinvis::app {

namespace {
using Options = std::vector<OptionText>;
const std::string kSphere = "builtin:sphere";  // the paper's distorted sphere
const Options kSphereView{{"camera", "dist=0.72"}};
// Options of the sphere's view followed by `more`.
Options sphere(const Options& more) {
  Options out = kSphereView;
  out.insert(out.end(), more.begin(), more.end());
  return out;
}
// Fig. 17: principal directions are defined everywhere on a torus.
const Options kTorusTexture{{"camera", "up=0,0,1,el=35"}, {"surface_texture", "lic:pcd2"}, {"texture_size", "1024"}};
const Options kTorusOrbit{{"camera", "up=0,0,1,el=35"}, {"orbit", "180"}};
const Options kHeightfieldView{{"camera", "up=0,0,1,el=65"}};
const Options kOrbital{{"iso", "0.2,0.45"}, {"camera", "dist=0.8"}, {"volume_step", "2"}};
}  // namespace

const std::vector<GalleryClip>& galleryClips() {
  static const std::vector<GalleryClip> clips = {
      {"pcd",
       "PCD: random motion vs. following the first principal direction",
       "pcd.mpg: with no rules the particles wander in random directions and say little about the "
       "shape; following the first principal curvature direction (Sec. IV-B, Eq. 2) they trace it.",
       {"without: random motion (no rules)", kSphere, sphere({{"rules", "none"}})},
       {"with: first principal direction", kSphere, sphere({{"rules", "pcd"}})},
       "pcd_alignment",
       GalleryExpect::Higher,
       0.15},
      {"flocking",
       "Flocking: PCD alone vs. PCD + flocking",
       "flocking.mpg: PCD alone leaves each particle its own sign of the principal direction, so "
       "neighbours run against each other; flocking (Sec. IV-C, Eq. 3) makes them move together.",
       {"without: PCD alone", kSphere, sphere({{"rules", "pcd"}})},
       {"with: PCD + flocking", kSphere, sphere({{"rules", "pcd,flock"}})},
       "direction_consistency",
       GalleryExpect::Higher,
       0.2},
      {"water",
       "Water: PCD vs. PCD + a preferred direction down the shape",
       "The Venus sequence: a preferred direction (Sec. IV-C, Eq. 4) pointing down the screen "
       "makes particles run down the shape like water, while still leaning toward the "
       "principal direction. Checked: downward_flow, the mean of d . (0,-1,0) over the particles.",
       {"without: PCD alone", kSphere, sphere({{"rules", "pcd"}})},
       {"with: PCD + preferred direction down", kSphere,
        sphere({{"rules", "pcd,prefer"}, {"prefer", "0,-1,0:0.06"}})},
       "downward_flow",
       GalleryExpect::Higher,
       0.2},
      {"density",
       "Density: PCD alone (ridges fill up) vs. PCD + magnetic repulsion",
       "density.mpg: following the principal direction, particles gather along ridges and leave "
       "other regions empty (600 warm-up steps show it); magnetic repulsion (Sec. IV-D) spreads "
       "them evenly again. Checked: nn_distance_cv, lower is more even.",
       {"without: PCD alone", kSphere, sphere({{"rules", "pcd"}, {"warmup", "600"}})},
       {"with: PCD + magnetic repulsion", kSphere, sphere({{"rules", "pcd,repel"}, {"warmup", "600"}})},
       "nn_distance_cv",
       GalleryExpect::Lower,
       0.1},
      {"curvature",
       "Curvature pruning: even density vs. fewer particles where curved",
       "Sec. IV-D: \"the calculated density can be artificially manipulated based on curvature "
       "magnitude to further prune particles\". With density.curvature=2 the flat sides of the "
       "ellipsoid keep more particles than its tips, and respawn and repulsion hold that density. "
       "Checked: curvature_density_ratio, particles per area in the flattest quarter over the most "
       "curved quarter.",
       {"without: every rule, even density", "builtin:ellipsoid", {{"warmup", "800"}}},
       {"with: density.curvature=2", "builtin:ellipsoid", {{"set", "density.curvature=2"}, {"warmup", "800"}}},
       "curvature_density_ratio",
       GalleryExpect::Higher,
       0.3},
      {"fill",
       "Umbilic regions: principal directions alone vs. a filling line field",
       "Beyond the paper (its Sec. IX limitation): on the capsule's hemispherical caps the first "
       "principal direction is undefined and PCD-guided particles wander; with pcd.fill=1 they "
       "follow a smooth line field that agrees with the principal directions on the sides and "
       "carries them round the poles.",
       {"without: PCD, repulsion, density", "builtin:capsule", {{"rules", "pcd,repel,density"}}},
       {"with: pcd.fill=1", "builtin:capsule", {{"rules", "pcd,repel,density"}, {"set", "pcd.fill=1"}}},
       "",
       GalleryExpect::None,
       0},
      {"size",
       "Particle size: too small vs. too large (shown, not checked)",
       "size.mpg: tiny particles are hard to see and do little; large ones cover the surface like "
       "splats and hide their own motion. Same simulation, all rules; only the size differs.",
       {"1 pixel: hard to see", kSphere, sphere({{"particle_size", "1"}})},
       {"16 pixels: motion hidden", kSphere, sphere({{"particle_size", "16"}})},
       "",
       GalleryExpect::None,
       0},
      {"comparison",
       "A still shaded image vs. the same with particles (shown, not checked)",
       "comparison.mpg: the height field of the user study (Sec. VII) seen from above is ambiguous "
       "as a still shaded image; the particles' motion adds the missing shape cues.",
       {"still shaded image", "builtin:heightfield", kHeightfieldView, false},
       {"with particles, all rules", "builtin:heightfield", kHeightfieldView},
       "",
       GalleryExpect::None,
       0},
      {"view",
       "View change: the camera orbits while particles flow (shown, not checked)",
       "mouse2.mpg: the view turns half a circle during the clip; the flow stays on the shape and "
       "keeps its direction as the view changes.",
       {"shaded, orbiting", "builtin:torus", kTorusOrbit, false},
       {"with particles, orbiting", "builtin:torus", kTorusOrbit},
       "",
       GalleryExpect::None,
       0},
      {"volume",
       "Volume: two level sets of builtin:orbital over DVR (shown, not checked)",
       "neghip.mpg, Fig. 9: direct volume rendering gives the context, particles on the level sets "
       "0.2 and 0.45 (a particle transfer function with two peaks, Sec. IV-D) show their shape.",
       {"direct volume rendering alone", "builtin:orbital", kOrbital, false},
       {"with particles on two level sets", "builtin:orbital", kOrbital},
       "",
       GalleryExpect::None,
       0},
      {"texture",
       "Fig. 17: d2 texture alone vs. with d1 particles (shown, not checked)",
       "Fig. 17 (a) and (c), Sec. VIII: a static line integral convolution texture along the second "
       "principal direction, fixed to the surface in its atlas (--surface-texture lic:pcd2), and the "
       "same texture with particles following the first direction over it; the texture keeps the "
       "shading underneath and the particles stay visible. (b), particles alone, is the right half "
       "of the pcd clip.",
       {"(a) texture along d2 alone", "builtin:torus", kTorusTexture, false},
       {"(c) + particles along d1", "builtin:torus", [] {
         Options o = kTorusTexture;
         o.push_back({"rules", "pcd"});
         return o;
       }()},
       "",
       GalleryExpect::None,
       0},
  };
  return clips;
}

JobOptions galleryHalfOptions(const GalleryHalf& half, const GallerySettings& settings) {
  JobOptions job;
  job.input = half.input;
  setOption(job, "color", "direction");  // Sec. IV-E: toward the viewer warm, receding cool
  try {
    setOptions(job, half.options);
    setOptions(job, galleryHalfOverrides(settings));
  } catch (const InputError& e) {
    KINVIS_CHECK(false, "gallery half '" + half.label + "': " + commandLineMessage(e));
  }
  return job;
}

std::vector<OptionText> galleryHalfOverrides(const GallerySettings& settings) {
  return {{"particles", std::to_string(settings.particles)},
          {"seed", std::to_string(settings.seed)},
          {"frames", std::to_string(settings.frames)},
          {"size", std::to_string(settings.width) + "x" + std::to_string(settings.height)}};
}

std::string galleryHalfCommand(const GalleryHalf& half, const GallerySettings& settings) {
  std::vector<OptionText> options = {{"color", "direction"}};
  options.insert(options.end(), half.options.begin(), half.options.end());
  const std::vector<OptionText> overrides = galleryHalfOverrides(settings);
  options.insert(options.end(), overrides.begin(), overrides.end());
  return "kinvis render " + shellWord(half.input) + " " + commandLineWords(options) + " -o HALF.mp4" +
         (half.particles ? "" : "  (the gallery draws this half without its particles)");
}

const std::vector<std::string>& galleryMissingClips() {
  static const std::vector<std::string> missing = {};
  return missing;
}

const std::vector<std::pair<std::string, std::string>>& galleryMetricLabels() {
  static const std::vector<std::pair<std::string, std::string>> labels = {
      {"pcd_alignment", "PCD ALIGN"},
      {"direction_consistency", "CONSIST"},
      {"nn_distance_cv", "NN CV"},
      {"downward_flow", "DOWN"},
  };
  return labels;
}

}  // namespace kinvis::app
