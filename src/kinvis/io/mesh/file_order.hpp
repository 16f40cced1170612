#pragma once
// The file's own vertex order, kept through the import (DEPENDENCIES.md trap 12): assimp hands
// some formats back as one vertex per face corner (OBJ, STL), and welding renumbers the rest.
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis::meshio {

/// For each vertex of the file, in the file's order, the index of one of `imported` (assimp's
/// vertices in world space, before welding) at that vertex, or -1 when none is (an OBJ vertex
/// no face uses). What "the file's order" is per format is in docs/input-formats.md.
/// ext: lower-case extension with the dot; bytes: the whole file. Empty when the OBJ's vertex
/// list cannot be matched to what assimp read (a log::warning says so). objVertices: an OBJ's
/// vertices in the file's order (readObjVertices); unused for other formats.
std::vector<int32_t> fileVertexMap(const std::string& path, const std::string& ext, const std::string& bytes,
                                   const std::vector<Vec3f>& imported, const std::vector<Vec3f>& objVertices);

}  // namespace kinvis::meshio
