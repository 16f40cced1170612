// The table of Sec. VI's demonstration clips. Every half colours particles by direction
// (Sec. IV-E) unless its arguments say otherwise; the gallery adds --particles, --frames, --size.
#include "gallery_clips.hpp"

namespace kinvis::app {

namespace {
const std::string kSphere = "builtin:sphere --camera dist=0.72 ";  // the paper's distorted sphere
const std::string kTorusTexture =  // Fig. 17: principal directions are defined everywhere on a torus
    "builtin:torus --camera up=0,0,1,el=35 --surface-texture lic:pcd2 --texture-size 1024 ";
}  // namespace

const std::vector<GalleryClip>& galleryClips() {
  static const std::vector<GalleryClip> clips = {
      {"pcd",
       "PCD: random motion vs. following the first principal direction",
       "pcd.mpg: with no rules the particles wander in random directions and say little about the "
       "shape; following the first principal curvature direction (Sec. IV-B, Eq. 2) they trace it.",
       {"without: random motion (no rules)", kSphere + "--rules none"},
       {"with: first principal direction", kSphere + "--rules pcd"},
       "pcd_alignment",
       GalleryExpect::Higher,
       0.15},
      {"flocking",
       "Flocking: PCD alone vs. PCD + flocking",
       "flocking.mpg: PCD alone leaves each particle its own sign of the principal direction, so "
       "neighbours run against each other; flocking (Sec. IV-C, Eq. 3) makes them move together.",
       {"without: PCD alone", kSphere + "--rules pcd"},
       {"with: PCD + flocking", kSphere + "--rules pcd,flock"},
       "direction_consistency",
       GalleryExpect::Higher,
       0.2},
      {"water",
       "Water: PCD vs. PCD + a preferred direction down the shape",
       "The Venus sequence: a preferred direction (Sec. IV-C, Eq. 4) pointing down the screen "
       "makes particles run down the shape like water, while still leaning toward the "
       "principal direction. Checked: downward_flow, the mean of d . (0,-1,0) over the particles.",
       {"without: PCD alone", kSphere + "--rules pcd"},
       {"with: PCD + preferred direction down",
        kSphere + "--rules pcd,prefer --prefer 0,-1,0:0.06"},
       "downward_flow",
       GalleryExpect::Higher,
       0.2},
      {"density",
       "Density: PCD alone (ridges fill up) vs. PCD + magnetic repulsion",
       "density.mpg: following the principal direction, particles gather along ridges and leave "
       "other regions empty (600 warm-up steps show it); magnetic repulsion (Sec. IV-D) spreads "
       "them evenly again. Checked: nn_distance_cv, lower is more even.",
       {"without: PCD alone", kSphere + "--rules pcd --warmup 600"},
       {"with: PCD + magnetic repulsion", kSphere + "--rules pcd,repel --warmup 600"},
       "nn_distance_cv",
       GalleryExpect::Lower,
       0.1},
      {"size",
       "Particle size: too small vs. too large (shown, not checked)",
       "size.mpg: tiny particles are hard to see and do little; large ones cover the surface like "
       "splats and hide their own motion. Same simulation, all rules; only the size differs.",
       {"1 pixel: hard to see", kSphere + "--particle-size 1"},
       {"16 pixels: motion hidden", kSphere + "--particle-size 16"},
       "",
       GalleryExpect::None,
       0},
      {"comparison",
       "A still shaded image vs. the same with particles (shown, not checked)",
       "comparison.mpg: the height field of the user study (Sec. VII) seen from above is ambiguous "
       "as a still shaded image; the particles' motion adds the missing shape cues.",
       {"still shaded image", "builtin:heightfield --camera up=0,0,1,el=65", false},
       {"with particles, all rules", "builtin:heightfield --camera up=0,0,1,el=65"},
       "",
       GalleryExpect::None,
       0},
      {"view",
       "View change: the camera orbits while particles flow (shown, not checked)",
       "mouse2.mpg: the view turns half a circle during the clip; the flow stays on the shape and "
       "keeps its direction as the view changes.",
       {"shaded, orbiting", "builtin:torus --camera up=0,0,1,el=35 --orbit 180", false},
       {"with particles, orbiting", "builtin:torus --camera up=0,0,1,el=35 --orbit 180"},
       "",
       GalleryExpect::None,
       0},
      {"volume",
       "Volume: two level sets of builtin:orbital over DVR (shown, not checked)",
       "neghip.mpg, Fig. 9: direct volume rendering gives the context, particles on the level sets "
       "0.2 and 0.45 (a particle transfer function with two peaks, Sec. IV-D) show their shape.",
       {"direct volume rendering alone",
        "builtin:orbital --iso 0.2,0.45 --camera dist=0.8 --volume-step 2", false},
       {"with particles on two level sets",
        "builtin:orbital --iso 0.2,0.45 --camera dist=0.8 --volume-step 2"},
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
       {"(a) texture along d2 alone", kTorusTexture, false},
       {"(c) + particles along d1", kTorusTexture + "--rules pcd"},
       "",
       GalleryExpect::None,
       0},
  };
  return clips;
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
