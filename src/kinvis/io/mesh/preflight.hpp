#pragma once
// Checks done on a mesh file's bytes before assimp sees it: assimp crashes on a truncated binary
// PLY (DEPENDENCIES.md trap 5) and silently accepts short or out-of-range OFF/PLY/STL data, so
// lengths, counts and OFF indices are checked against the headers here.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis::meshio {

/// What checkPlyLength read of a PLY's header.
struct PlyHeader {
  int64_t vertices = 0;    ///< the vertex count it declares
  bool binary = false;
  uint64_t bodyStart = 0;  ///< the first byte after the end_header line
};

/// Throws InputError(path, "byte N" or "line N", ...) when a PLY's body is shorter than its header
/// declares (binary: by byte length; ASCII: by tokens), or its header is malformed.
/// bytes: the whole file.
PlyHeader checkPlyLength(const std::string& path, const std::string& bytes);

/// The bytes assimp must be given for a binary PLY to read its body as written, where they are
/// not the file's own: assimp drops a '\n' that begins the body (meant for a header line ending
/// "\r\n"), so a body whose first byte is 0x0a (a little-endian float's low byte: about one
/// file in 256) was read one byte off, and its faces were garbage or crashed assimp
/// (fuzz_mesh_ply). The same bytes with the end_header line ended "\r\n" are read whole.
std::optional<std::string> plyAsAssimpReadsIt(const std::string& bytes, const PlyHeader& header);

/// The positions of an OBJ's vertices in the file's order, as assimp's OBJ reader computes them.
/// Throws InputError(path, "line N", ...) where that reader would read a line otherwise than it
/// is written, which it does without a word: a vertex or face line indented by a blank (skipped),
/// a vertex of other than 3, 4 or 6 numbers or with a number such as ".5" (dropped), a face corner
/// with a sign, a leading zero or a trailing comment, a number split by its 4 KiB buffer; and
/// where a face's vertex index is out of range. bytes: the whole file.
std::vector<Vec3f> readObjVertices(const std::string& path, const std::string& bytes);

/// Throws InputError when a binary STL is shorter than 84 + 50 * triangle count bytes, or an
/// ASCII STL has an incomplete facet or no endsolid. bytes: the whole file.
void checkStlLength(const std::string& path, const std::string& bytes);

/// Throws InputError(path, "line N", ...) when an ASCII OFF file is short of its declared
/// vertices or faces, or a face index is out of range. bytes: the whole file. Returns the vertex
/// count the file declares.
int64_t checkOff(const std::string& path, const std::string& bytes);

/// Throws InputError when a GLB's header or chunk lengths do not fit the file, or it is not
/// glTF 2.0 with a JSON first chunk. bytes: the whole file.
void checkGlb(const std::string& path, const std::string& bytes);

/// Throws InputError when a .gltf is not well-formed JSON with an asset.version (assimp reads
/// past its buffer on some broken JSON), or a triangle primitive's index (or, without indices,
/// position) count is not a multiple of 3. Returns the triangles the primitives of the scene
/// assimp reads declare, for checkGltfTriangles; none when the file is shaped in a way this does
/// not follow (assimp then judges it alone). bytes: the whole file.
std::optional<uint64_t> checkGltf(const std::string& path, const std::string& bytes);
/// The same for a GLB's JSON chunk; call after checkGlb.
std::optional<uint64_t> checkGlbJson(const std::string& path, const std::string& bytes);
/// The JSON check itself; `where` goes into the error ("byte 20").
std::optional<uint64_t> checkGltfJson(const std::string& path, const std::string& json, const std::string& where);
/// Throws InputError when assimp read fewer triangles than `declared`: it drops, without a word,
/// a triangle with an index beyond its primitive's POSITION accessor.
void checkGltfTriangles(const std::string& path, uint64_t declared, uint64_t read);
/// True when bytes look like an ASCII STL ("solid" followed by text facets).
bool isAsciiStl(const std::string& bytes);

}  // namespace kinvis::meshio
