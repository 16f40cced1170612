#pragma once
// Static oriented texture in the surface atlas (Sec. VIII, after Interrante): line integral
// convolution of white noise along a principal direction field, or stroke hatching along it, for
// comparing kinetic visualization with brush-like strokes that "follow the shape" (Fig. 17).
#include <cstdint>
#include <vector>

#include "kinvis/mesh/atlas.hpp"
#include "kinvis/mesh/curvature.hpp"
#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// How the strokes of an oriented texture are made.
enum class OrientedTextureStyle {
  Lic,    ///< line integral convolution of white noise along the field (Cabral and Leedom 1993)
  Hatch,  ///< short dark anti-aliased strokes along the field from seeds on a jittered grid
};

/// Parameters of makeOrientedTexture. Like the particles' (Sec. VIII): primitive size
/// (strokeWidth), density and stroke length.
struct OrientedTextureOptions {
  OrientedTextureStyle style = OrientedTextureStyle::Lic;
  int field = 1;  ///< 1 = first principal direction (d1), 2 = second (d2)
  float strokeLength =
      0.1f;              ///< LIC kernel length / hatch stroke length along the field, world units
  float density = 0.5f;  ///< LIC: fraction of white noise texels; hatch: fraction of the surface
                         ///< under strokes; in (0, 1)
  float strokeWidth = 0.01f;    ///< hatch: stroke width, world units (at least one texel is drawn)
  float minAnisotropy = 0.15f;  ///< below this (|k1|-|k2|)/(|k1|+|k2|) the texture is flat grey;
                                ///< full contrast at twice it
  uint32_t seed = 1;            ///< white-noise seed
};

/// Per-texel stroke directions of a field, in the atlas texel frame (unit 2-D vectors; zero where
/// a texel shows no surface), and the anisotropy there.
struct AtlasDirections {
  std::vector<Vec2f> direction;   ///< per texel (row-major), unit, sign arbitrary
  std::vector<float> anisotropy;  ///< per texel, (|k1|-|k2|)/(|k1|+|k2|) in [0, 1]
};

/// Interpolates the chosen field (1 or 2) of `curvature` to every texel's surface point and maps it
/// into the chart's texel frame.
AtlasDirections atlasDirections(const TriMesh& mesh, const SurfaceAtlas& atlas,
                                const AtlasTexels& texels, const VertexCurvature& curvature,
                                int field);

/// An R8 atlas image (size*size, row-major, row j = texel row j): LIC of white noise or hatching
/// along the chosen field, fading to 128 (grey) where the field is undefined; gutters hold copies
/// of their chart's edge texels (so filtering brings no grey into seams), texels beyond them 128.
/// Throws InputError for bad options. Deterministic for a seed.
std::vector<uint8_t> makeOrientedTexture(const TriMesh& mesh, const SurfaceAtlas& atlas,
                                         const VertexCurvature& curvature,
                                         const OrientedTextureOptions& options = {});

}  // namespace kinvis
