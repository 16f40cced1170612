#pragma once
// Texture atlas of a mesh for the time-varying surface textures of Sec. V-A: every face gets its
// own texels, so particles splatted into the atlas can be drawn on the surface by texturing.
// Atlas frame: texel coordinates, x right and y up the rows; texel (i, j) covers
// [i, i+1] x [j, j+1] and row j is the j-th row of a row-major image (OpenGL's row order, t = y/size).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/mesh/topology.hpp"
#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Options for buildAtlas.
struct AtlasOptions {
  int size = 2048;               ///< texels per side (square)
  int gutter = 4;                ///< empty texels kept around each chart
  float maxChartAngleDeg = 50;   ///< largest angle between a face normal and its chart's mean normal
  bool useFileUvs = true;        ///< use TriMesh::cornerUvs when checkFileUvs accepts them
};

/// A mesh's texture atlas: per-corner texel coordinates and the chart of every face.
struct SurfaceAtlas {
  int size = 0;                           ///< texels per side
  int gutter = 0;                         ///< texels around each chart that dilation fills (AtlasOptions::gutter)
  std::vector<std::array<Vec2f, 3>> uv;   ///< per face and corner, in texels ([0,size]^2; texel (i,j) has centre (i+0.5, j+0.5))
  std::vector<int32_t> chartOfFace;       ///< chart of each face
  int32_t chartCount = 0;
  double texelsPerWorld = 0;              ///< mean texel density, texels per world unit
  double fill = 0;                        ///< fraction of texels owned by a chart
  bool fromFile = false;                  ///< the file's UVs were valid and used
};

/// Builds the atlas: the file's corner UVs when options.useFileUvs and checkFileUvs accepts them,
/// else generated charts (connected patches within the normal cone, projected onto their mean
/// normal plane, one texel density for all, shelf-packed with `gutter` empty texels around each).
/// Deterministic. Throws InputError for a size below 16 or a negative gutter.
SurfaceAtlas buildAtlas(const TriMesh& mesh, const MeshTopology& topology, const AtlasOptions& options = {});

/// "" when mesh.cornerUvs are usable for an atlas of size^2 texels; else the reason (missing,
/// not finite, outside [0,1], zero-area, overlapping).
std::string checkFileUvs(const TriMesh& mesh, int size);

/// The mesh split along chart seams for drawing: one UV per vertex.
struct AtlasMesh {
  std::vector<Vec3f> positions, normals;   ///< normals: area-weighted normals of the welded source mesh (no shading seams)
  std::vector<Vec2f> uv;                   ///< [0,1]^2 texture coordinates
  std::vector<std::array<int32_t, 3>> triangles;   ///< triangle f is source face f
};

/// Splits mesh vertices where their atlas UVs differ (chart seams), for a renderer.
AtlasMesh makeAtlasMesh(const TriMesh& mesh, const SurfaceAtlas& atlas);

/// Which surface point every texel shows: the rasterized atlas.
struct AtlasTexels {
  int size = 0;                     ///< texels per side
  std::vector<int32_t> face;        ///< per texel (row-major, j * size + i): owning face, -1 = none
  std::vector<Vec3f> point;         ///< per texel: world position of its surface point (unset where face = -1)
  int32_t facesWithoutTexels = 0;   ///< faces that own no texel (0 unless texels are far too coarse)
};

/// Rasterizes the atlas: a texel belongs to the face whose UV triangle holds its centre; a face
/// too small to hold any centre takes the texel under its centroid (from a face that has others).
AtlasTexels rasterizeAtlas(const TriMesh& mesh, const SurfaceAtlas& atlas);

}  // namespace kinvis
