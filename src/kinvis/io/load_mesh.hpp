#pragma once
// Mesh input: files through assimp (OBJ, PLY ascii/binary, OFF, STL ascii/binary, glTF .gltf/.glb)
// and builtin:NAME specs. Every mesh comes back welded, triangulated, with all scene meshes merged
// in world space (node transforms applied) and degenerate triangles dropped (one log::warning).
#include <string>

#include "kinvis/mesh/tri_mesh.hpp"

namespace kinvis {

/// Reads a mesh file; throws InputError(path, where, what) for a missing, empty, truncated or
/// malformed file, NaN coordinates, out-of-range indices, no triangles or an unknown extension.
/// report (optional): what welding and cleaning changed (degenerate faces dropped, ...).
TriMesh loadMeshFile(const std::string& path, CleanReport* report = nullptr);

/// A builtin:NAME?... mesh spec (see makeBuiltinMesh) or a mesh file path; report as above
/// (all zero for builtins).
TriMesh loadMesh(const std::string& spec, CleanReport* report = nullptr);

/// True when path has a mesh file extension (.obj .ply .off .stl .gltf .glb, any case).
bool isMeshPath(const std::string& path);

}  // namespace kinvis
