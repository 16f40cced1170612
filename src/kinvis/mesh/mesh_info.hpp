#pragma once
// What kinvis sees in a mesh before it runs (`kinvis info`, issue 14): counts, topology,
// bounding box and the range of the curvature the principal-direction rule follows.
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/mesh/curvature.hpp"
#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Spread of a per-vertex quantity: extremes and percentiles (nearest rank).
struct ValueSpread {
  double min = 0, p5 = 0, median = 0, p95 = 0, max = 0;
};

/// Numbers describing a loaded mesh.
struct MeshInfo {
  int32_t vertices = 0;           ///< welded vertices the simulation uses
  int32_t fileVertices = 0;       ///< vertices in the file's list (per-vertex output lines)
  int32_t unusedFileVertices = 0; ///< file vertices no triangle uses (output `nan` lines)
  int32_t faces = 0;              ///< triangles after cleaning
  int32_t components = 0;         ///< edge-connected components of faces
  int32_t boundaryEdges = 0;      ///< edges with one face
  int32_t nonManifoldEdges = 0;   ///< edges with three or more faces
  int32_t degenerateDropped = 0;  ///< zero-area or repeated-corner triangles dropped at load
  Box3 bounds;                    ///< world units
  double area = 0;                ///< world units squared
  ValueSpread k1, k2;             ///< principal curvatures over the vertices, 1/world units
};

/// Describes mesh; degenerateDropped comes from the loader (CleanReport), curvature from
/// computeCurvature(mesh, options).
MeshInfo describeMesh(const TriMesh& mesh, int32_t degenerateDropped = 0, const CurvatureOptions& options = {});

/// Spread of values (copied, partially sorted); all zero when empty.
ValueSpread spreadOf(std::vector<double> values);

/// How finely 32-bit float positions, as kinvis holds a mesh, resolve its shape: the step
/// between neighbouring floats at its largest coordinate against its median edge. A mesh far
/// from the origin for its size (a georeferenced scan: 4e6 m away, 2 m across) has steps of
/// 0.5 m, and loses its shape before kinvis sees it.
struct CoordinateResolution {
  double largest = 0;     ///< the largest |coordinate|
  double step = 0;        ///< float spacing there
  double medianEdge = 0;  ///< over the triangles' edges (up to 600,000 of them, spread over the mesh)
};
CoordinateResolution coordinateResolution(const TriMesh& mesh);

/// Logs one warning naming `source` where the step is 1 % of the median edge or more: the
/// curvature, and the directions particles follow, are then visibly noisy (at 25 % and more
/// triangles collapse), and the remedy is the user's: move the mesh near the origin.
void warnIfCoordinatesCoarse(const TriMesh& mesh, const std::string& source);

}  // namespace kinvis
