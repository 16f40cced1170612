// File vertex order per format. PLY, OFF and glTF come out of assimp indexed, in the file's
// order; OBJ comes out one vertex per corner, so its `v` lines are read again here with assimp's
// own number parser (so positions match bit for bit); STL has no vertex list at all.
#include "kinvis/io/mesh/file_order.hpp"

#include <assimp/fast_atof.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "kinvis/core/classic_numbers.hpp"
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

/// What assimp's number parser throws here (its own DeadlyImportError is not exported).
struct NumberError : std::runtime_error {
  template <class... Args>
  explicit NumberError(Args&&...) : std::runtime_error("not a number") {}
};

using FirstIndex = std::unordered_map<Vec3f, int32_t, PositionKey>;

FirstIndex firstIndexOfPosition(const std::vector<Vec3f>& positions) {
  FirstIndex first;
  first.reserve(positions.size());
  for (size_t v = 0; v < positions.size(); ++v) first.try_emplace(positions[v], int32_t(v));
  return first;
}

/// The positions of an OBJ's `v` lines, as assimp's OBJ parser computes them.
std::vector<Vec3f> objVertexPositions(const std::string& bytes) {
  std::vector<Vec3f> out;
  size_t pos = 0;
  std::vector<std::string> tokens;
  while (pos < bytes.size()) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    size_t p = pos;
    while (p < end && (bytes[p] == ' ' || bytes[p] == '\t')) ++p;
    if (p + 1 < end && bytes[p] == 'v' && (bytes[p + 1] == ' ' || bytes[p + 1] == '\t')) {
      tokens.clear();
      for (size_t q = p + 1; q < end;) {
        while (q < end && std::isspace(static_cast<unsigned char>(bytes[q]))) ++q;
        if (q >= end || bytes[q] == '#') break;
        const size_t start = q;
        while (q < end && !std::isspace(static_cast<unsigned char>(bytes[q]))) ++q;
        tokens.emplace_back(bytes, start, q - start);
      }
      float c[4] = {0, 0, 0, 1};
      for (size_t k = 0; k < tokens.size() && k < 4; ++k) Assimp::fast_atoreal_move<float, NumberError>(tokens[k].c_str(), c[k]);
      if (tokens.size() == 4 && c[3] != 0)  // homogeneous x y z w, as assimp divides it
        out.emplace_back(c[0] / c[3], c[1] / c[3], c[2] / c[3]);
      else
        out.emplace_back(c[0], c[1], c[2]);
    }
    pos = end + 1;
  }
  return out;
}

/// The vertex count a PLY or OFF header declares, or -1 when it cannot be read.
int64_t declaredVertexCount(const std::string& ext, const std::string& bytes) {
  ClassicIStream in(bytes.substr(0, std::min<size_t>(bytes.size(), 1 << 16)));
  std::string word;
  int64_t n = -1;
  if (ext == ".off") {
    in >> word;  // OFF, COFF, NOFF...
    while (in >> word && word[0] == '#') std::getline(in, word);
    try {
      n = std::stoll(word);
    } catch (const std::exception&) {
      n = -1;
    }
    return n;
  }
  for (std::string line; std::getline(in, line) && line.rfind("end_header", 0) != 0;) {
    ClassicIStream row(line);
    std::string element, name;
    if (row >> element >> name >> n && element == "element" && name == "vertex") return n;
  }
  return -1;
}

}  // namespace

std::vector<int32_t> fileVertexMap(const std::string& path, const std::string& ext, const std::string& bytes,
                                   const std::vector<Vec3f>& imported) {
  std::vector<int32_t> map;
  if (ext == ".stl") {  // no vertex list: each distinct corner position, in order of first use
    const FirstIndex first = firstIndexOfPosition(imported);
    for (size_t v = 0; v < imported.size(); ++v)
      if (first.at(imported[v]) == int32_t(v)) map.push_back(int32_t(v));
    return map;
  }
  if (ext != ".obj") {  // PLY, OFF, glTF: assimp keeps the file's vertex list as it is
    const int64_t declared = ext == ".ply" || ext == ".off" ? declaredVertexCount(ext, bytes) : -1;
    if (declared >= 0 && declared != int64_t(imported.size())) {  // e.g. split at per-face UVs
      log::warning(path + ": the importer did not keep the vertex list; per-vertex output is in load order");
      return {};
    }
    map.resize(imported.size());
    for (size_t v = 0; v < imported.size(); ++v) map[v] = int32_t(v);
    return map;
  }
  std::vector<Vec3f> filePositions;
  try {
    filePositions = objVertexPositions(bytes);
  } catch (const std::exception&) {
    filePositions.clear();
  }
  const FirstIndex first = firstIndexOfPosition(imported);
  const FirstIndex fileFirst = firstIndexOfPosition(filePositions);
  for (const Vec3f& p : imported)
    if (!fileFirst.count(p)) {
      log::warning(path + ": cannot match the vertex list to the faces; per-vertex output is in load order");
      return {};
    }
  map.reserve(filePositions.size());
  for (const Vec3f& p : filePositions) {
    const auto it = first.find(p);
    map.push_back(it == first.end() ? -1 : it->second);
  }
  return map;
}

}  // namespace kinvis::meshio
