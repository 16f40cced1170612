// File vertex order per format. PLY, OFF and glTF come out of assimp indexed, in the file's
// order; OBJ comes out one vertex per corner, so its vertices as the OBJ check read them with
// assimp's own number parser (readObjVertices: positions match bit for bit) are matched to what
// assimp read; STL has no vertex list at all.
#include "kinvis/io/mesh/file_order.hpp"

#include <algorithm>
#include <cstring>
#include <unordered_map>

#include "kinvis/core/log.hpp"

namespace kinvis::meshio {

namespace {

struct PositionKey {
  size_t operator()(const Vec3f& p) const {
    size_t h = 0;
    for (int a = 0; a < 3; ++a) {
      const float c = p[a] + 0.0f;  // -0 and +0 are the same position
      uint32_t bits;
      std::memcpy(&bits, &c, sizeof bits);
      h = h * 0x9E3779B97F4A7C15ull + bits;
    }
    return h;
  }
};

using FirstIndex = std::unordered_map<Vec3f, int32_t, PositionKey>;

FirstIndex firstIndexOfPosition(const std::vector<Vec3f>& positions) {
  FirstIndex first;
  first.reserve(positions.size());
  for (size_t v = 0; v < positions.size(); ++v) first.try_emplace(positions[v], int32_t(v));
  return first;
}

}  // namespace

std::vector<int32_t> fileVertexMap(const std::string& path, const std::string& ext, const std::vector<Vec3f>& imported,
                                   const FileVertexList& file) {
  std::vector<int32_t> map;
  if (ext == ".stl") {  // no vertex list: each distinct corner position, in order of first use
    const FirstIndex first = firstIndexOfPosition(imported);
    for (size_t v = 0; v < imported.size(); ++v)
      if (first.at(imported[v]) == int32_t(v)) map.push_back(int32_t(v));
    return map;
  }
  if (ext != ".obj") {  // PLY, OFF, glTF: assimp keeps the file's vertex list as it is
    if (file.declared >= 0 && file.declared != int64_t(imported.size())) {  // e.g. split at per-face UVs
      log::warning(path + ": the importer did not keep the vertex list; per-vertex output is in load order");
      return {};
    }
    map.resize(imported.size());
    for (size_t v = 0; v < imported.size(); ++v) map[v] = int32_t(v);
    return map;
  }
  const FirstIndex first = firstIndexOfPosition(imported);
  const FirstIndex fileFirst = firstIndexOfPosition(file.positions);
  for (const Vec3f& p : imported)
    if (!fileFirst.count(p)) {
      log::warning(path + ": cannot match the vertex list to the faces; per-vertex output is in load order");
      return {};
    }
  map.reserve(file.positions.size());
  for (const Vec3f& p : file.positions) {
    const auto it = first.find(p);
    map.push_back(it == first.end() ? -1 : it->second);
  }
  return map;
}

}  // namespace kinvis::meshio
