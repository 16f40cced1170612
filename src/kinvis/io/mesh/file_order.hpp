#pragma once
// The file's own vertex order, kept through the import (DEPENDENCIES.md trap 12): assimp hands
// some formats back as one vertex per face corner (OBJ, STL), and welding renumbers the rest.
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis::meshio {

/// A mesh file's vertex list as the format's check read it (preflight.hpp), before assimp.
struct FileVertexList {
  std::vector<Vec3f> positions;  ///< an OBJ's vertices in the file's order (readObjVertices)
  int64_t declared = -1;         ///< the vertex count a PLY or OFF header declares; -1 for others
};

/// For each vertex of the file, in the file's order, the index of one of `imported` (assimp's
/// vertices in world space, before welding) at that vertex, or -1 when none is (an OBJ vertex
/// no face uses). What "the file's order" is per format is in docs/input-formats.md.
/// ext: lower-case extension with the dot. Empty when assimp did not keep a PLY's or OFF's vertex
/// list, or an OBJ's cannot be matched to what assimp read (a log::warning says so).
std::vector<int32_t> fileVertexMap(const std::string& path, const std::string& ext, const std::vector<Vec3f>& imported,
                                   const FileVertexList& file);

}  // namespace kinvis::meshio
