#pragma once
// How particles look (Sec. IV-E colour, Sec. IV-F size and shape), as plain settings shared by the
// appearance stage and the renderer's particle pass. No OpenGL here (STYLE.md point 1).
#include <cstdint>
#include <string>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// Particle shapes of Sec. IV-F and Fig. 11.
enum class ParticleShape : uint32_t {
  Point = 0,        ///< round point of constant screen size (pixels)
  Perspective = 1,  ///< round billboard of constant world size: nearer is larger (Fig. 11)
  Density = 2,      ///< round point whose screen size grows where particles are sparse
  Disc = 3,         ///< round disc lying in the tangent plane, perpendicular to the normal (Fig. 11)
  Stroke = 4,       ///< motion-blurred stroke along the recent path (a temporal antialias)
};

/// Colour modes of Sec. IV-E as bit flags; each alone or combined (0 = constant colour).
enum ColorModeBits : uint32_t {
  kColorConstant = 0,
  kColorLighting = 1u << 0,   ///< Gooch warm-to-cool hue by lighting
  kColorDirection = 1u << 1,  ///< colour temperature by direction: toward the viewer warmer
  kColorCurvature = 1u << 2,  ///< colour map of the curvature magnitude sqrt(k1^2 + k2^2)
  kColorGradient = 1u << 3,   ///< colour map of the gradient magnitude (volumes)
  kColorView = 1u << 4,       ///< by the view vector: full colour facing the viewer, dark toward silhouettes
};

/// Appearance settings for every particle.
struct ParticleStyle {
  Vec3f color{1.0f, 0.52f, 0.08f};  ///< base colour, linear RGB in [0,1] (orange: far from the grey surface)
  uint32_t colorModes = kColorConstant;  ///< ColorModeBits
  ParticleShape shape = ParticleShape::Point;
  float sizePixels = 4.0f;      ///< diameter in pixels (world shapes: at the camera's target distance)
  float colorBlend = 0.35f;     ///< weight of this frame's colour against the previous one, (0,1]
  float strokeFrames = 12.0f;   ///< stroke length as frames of recent motion (a long, thin mark:
                                ///< about 4 particle sizes at the default speed and view)
  float strokeWidth = 0.55f;    ///< stroke width / the particle size (a stroke covers about what
                                ///< a round point of that size does)
  float ambient = 0.6f;         ///< the particles' own light: ambient term (keeps them bright in shadow)
  float diffuse = 0.45f;        ///< the particles' own light: diffuse term
  float scalarMax = 0.0f;       ///< top of the colour map's scalar range; 0 = fixed at the first frame
};

/// Parses a shape name: point, perspective, density, disc, stroke. Throws InputError(option, ...).
ParticleShape parseParticleShape(const std::string& text, const std::string& option);
/// Name of a shape, as parseParticleShape accepts it.
std::string particleShapeName(ParticleShape shape);
/// Parses a '+'- or comma-separated list of constant, lighting, direction, curvature, gradient.
uint32_t parseColorModes(const std::string& text, const std::string& option);
/// The modes as parseColorModes reads them back: "direction+view", "constant" for none.
std::string colorModesName(uint32_t modes);
/// Checks that colour `modes` have the quantities they colour by: gradient (the volume's gradient
/// magnitude) needs a volume input, so on a surface it throws InputError(option, ...) instead of
/// silently giving one flat colour.
void checkColorModes(uint32_t modes, bool isSurface, const std::string& option);
/// Parses a colour: "#rrggbb", "R,G,B" in [0,1], or a name (orange, white, black, red, ...).
Vec3f parseColor(const std::string& text, const std::string& option);

}  // namespace kinvis
