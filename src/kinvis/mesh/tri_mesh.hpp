#pragma once
// A triangle mesh as plain data: the Dataset of DESIGN.md for surfaces.
#include <array>
#include <cstdint>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// Indexed triangle mesh. positions: #V world-space points (the file's own units);
/// triangles: #F counter-clockwise vertex index triples.
struct TriMesh {
  std::vector<Vec3f> positions;
  std::vector<std::array<int32_t, 3>> triangles;
  std::vector<std::array<Vec2f, 3>> cornerUvs;  ///< per face: the file's texture coordinates of its corners; empty = none
  /// For each vertex of the input file, in the file's order, the index it has here (-1: no
  /// triangle uses it). Empty: this order is the file's (builtins, arrays). docs/input-formats.md.
  std::vector<int32_t> vertexOfFileVertex;

  /// Number of vertices.
  int32_t vertexCount() const { return int32_t(positions.size()); }
  /// Number of triangles.
  int32_t faceCount() const { return int32_t(triangles.size()); }
  /// Bounding box of all vertices.
  Box3 bounds() const;
  /// Area-weighted unit normal of face f.
  Vec3f faceNormal(int32_t f) const;
  /// Area of face f, world units squared.
  float faceArea(int32_t f) const;
  /// Total surface area.
  double area() const;
  /// Vertices in the file's order: vertexOfFileVertex.size(), else vertexCount().
  int32_t fileVertexCount() const;
  /// For each file vertex in file order, its index here or -1 (identity when there is no map):
  /// write per-vertex output in this order so that line i belongs to the file's vertex i.
  std::vector<int32_t> fileOrder() const;
};

/// What cleanMesh changed, for the warnings the loader prints.
struct CleanReport {
  int32_t weldedVertices = 0;        ///< vertices merged into an equal-position vertex
  int32_t droppedDegenerate = 0;     ///< zero-area or repeated-index triangles removed
  int32_t droppedUnusedVertices = 0; ///< vertices no triangle referenced (only when asked)
};

/// Options for cleanMesh.
struct CleanOptions {
  bool weld = true;            ///< merge vertices with identical positions
  bool dropUnused = false;     ///< remove vertices that no triangle uses (renumbers vertices)
  double degenerateArea = 0.0; ///< triangles with area <= this * mean edge length^2 are dropped
};

/// Welds equal vertices and drops degenerate triangles in place (with their cornerUvs and
/// vertexOfFileVertex); keeps vertex order otherwise.
CleanReport cleanMesh(TriMesh& mesh, const CleanOptions& options = {});

/// The largest and smallest bounding-box diagonal (world units) validateMesh accepts. kinvis
/// computes in single precision: beyond 1e18 the squares of distances across the shape overflow
/// (the simulation's positions became NaN from about 1e25), below 1e-18 they are denormal.
inline constexpr double kMaxMeshDiagonal = 1e18, kMinMeshDiagonal = 1e-18;

/// Throws InputError(source, ...) unless every index is in range, every coordinate finite, and
/// the bounding box's diagonal 0 (left to the degenerate-triangle check) or within
/// [kMinMeshDiagonal, kMaxMeshDiagonal].
void validateMesh(const TriMesh& mesh, const std::string& source);

}  // namespace kinvis
