#pragma once
// Checks done on a mesh file's bytes before assimp sees it: assimp crashes on a truncated binary
// PLY (DEPENDENCIES.md trap 5), so binary PLY and STL lengths are checked against their headers.
#include <string>

namespace kinvis::meshio {

/// Throws InputError(path, "byte N", ...) when a binary PLY's body is shorter than its header
/// declares, or its header is malformed; does nothing for ASCII PLY. bytes: the whole file.
void checkPlyLength(const std::string& path, const std::string& bytes);

/// Throws InputError when a binary STL is shorter than 84 + 50 * triangle count bytes;
/// does nothing for ASCII STL. bytes: the whole file.
void checkStlLength(const std::string& path, const std::string& bytes);

/// True when bytes look like an ASCII STL ("solid" followed by text facets).
bool isAsciiStl(const std::string& bytes);

}  // namespace kinvis::meshio
