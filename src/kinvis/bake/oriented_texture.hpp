#pragma once
// Static oriented texture in the surface atlas (Sec. VIII, after Interrante): line integral
// convolution of white noise along a principal direction field, for comparing kinetic
// visualization with brush-like strokes that "follow the shape".
#include <cstdint>
#include <vector>

#include "kinvis/mesh/atlas.hpp"
#include "kinvis/mesh/curvature.hpp"
#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Parameters of makeOrientedTexture.
struct OrientedTextureOptions {
  int field = 1;                ///< 1 = first principal direction (d1), 2 = second (d2)
  float strokeLength = 0.1f;    ///< length of the convolution kernel along the field, world units
  float noiseDensity = 0.5f;    ///< fraction of noise texels that are white, in (0, 1)
  float minAnisotropy = 0.15f;  ///< below this (|k1|-|k2|)/(|k1|+|k2|) the texture is flat grey; full contrast at twice it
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
AtlasDirections atlasDirections(const TriMesh& mesh, const SurfaceAtlas& atlas, const AtlasTexels& texels,
                                const VertexCurvature& curvature, int field);

/// An R8 atlas image (size*size, row-major, row j = texel row j): LIC of white noise along the
/// chosen field, 128 = grey where the field is undefined and in gutters. Throws InputError for
/// bad options. Deterministic for a seed.
std::vector<uint8_t> makeOrientedTexture(const TriMesh& mesh, const SurfaceAtlas& atlas,
                                         const VertexCurvature& curvature,
                                         const OrientedTextureOptions& options = {});

}  // namespace kinvis
