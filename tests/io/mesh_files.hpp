#pragma once
// Small mesh files written by hand for the reader tests: a unit cube in every format.
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace kinvis::testfiles {

/// Unit cube [0,1]^3: 8 corners.
inline const std::array<std::array<float, 3>, 8> kCubeVertices = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0},
                                                                  {0, 1, 0}, {0, 0, 1}, {1, 0, 1},
                                                                  {1, 1, 1}, {0, 1, 1}}};
/// 12 outward counter-clockwise triangles of the cube.
inline const std::array<std::array<int, 3>, 12> kCubeTriangles = {
    {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
     {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}}};
/// 6 outward counter-clockwise quads of the cube.
inline const std::array<std::array<int, 4>, 6> kCubeQuads = {
    {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}}};

/// Directory for test files (KINVIS_TEST_TMP, else the system temp dir), created on demand. Each
/// test runs in its own process, in parallel with others, so the directory is the process's own:
/// two tests that write a file of the same name never read each other's.
inline std::filesystem::path tmpDir() {
  const char* env = std::getenv("KINVIS_TEST_TMP");
  std::filesystem::path dir = env && *env ? std::filesystem::path(env)
                                          : std::filesystem::temp_directory_path() / "kinvis-test";
  dir /= "mesh_io-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes bytes to tmpDir()/name and returns the path.
inline std::string writeFile(const std::string& name, const std::string& bytes) {
  const std::string path = (tmpDir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  return path;
}

/// s with the last occurrence of what replaced by with (built by concatenation: GCC 12 warns
/// falsely, -Wrestrict, on std::string::replace with a short literal).
inline std::string replaceLast(const std::string& s, const std::string& what, const std::string& with) {
  const size_t at = s.rfind(what);
  if (at == std::string::npos) return s;
  return s.substr(0, at) + with + s.substr(at + what.size());
}

/// Appends a value's bytes, little-endian (or big-endian when big).
template <class T>
void put(std::string& s, T value, bool big = false) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big)
    for (size_t i = sizeof(T); i-- > 0;) s.push_back(b[i]);
  else
    s.append(b, sizeof(T));
}

/// Cube as OBJ with quad faces.
inline std::string cubeObj() {
  std::string s = "# cube\no cube\n";
  for (auto& v : kCubeVertices)
    s += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (auto& q : kCubeQuads)
    s += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " +
         std::to_string(q[2] + 1) + " " + std::to_string(q[3] + 1) + "\n";
  return s;
}

/// Cube as OFF with quad faces.
inline std::string cubeOff() {
  std::string s = "OFF\n8 6 0\n";
  for (auto& v : kCubeVertices)
    s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (auto& q : kCubeQuads)
    s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
         " " + std::to_string(q[3]) + "\n";
  return s;
}

/// PLY header for the cube: format is ascii, binary_little_endian or binary_big_endian.
inline std::string plyHeader(const std::string& format, int vertices = 8, int faces = 12) {
  return "ply\nformat " + format + " 1.0\ncomment kinvis test\nelement vertex " +
         std::to_string(vertices) + "\nproperty float x\nproperty float y\nproperty float z\n" +
         "element face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

/// Cube as ASCII PLY.
inline std::string cubePlyAscii() {
  std::string s = plyHeader("ascii");
  for (auto& v : kCubeVertices)
    s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (auto& t : kCubeTriangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

/// Cube as binary PLY (little- or big-endian).
inline std::string cubePlyBinary(bool big) {
  std::string s = plyHeader(big ? "binary_big_endian" : "binary_little_endian");
  for (auto& v : kCubeVertices)
    for (float c : v) put(s, c, big);
  for (auto& t : kCubeTriangles) {
    put<uint8_t>(s, 3);
    for (int i : t) put<int32_t>(s, i, big);
  }
  return s;
}

/// Cube as ASCII STL (12 facets, unwelded corners).
inline std::string cubeStlAscii() {
  std::string s = "solid cube\n";
  for (auto& t : kCubeTriangles) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int i : t)
      s += "   vertex " + std::to_string(kCubeVertices[i][0]) + " " +
           std::to_string(kCubeVertices[i][1]) + " " + std::to_string(kCubeVertices[i][2]) + "\n";
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid cube\n";
}

/// Cube as binary STL.
inline std::string cubeStlBinary() {
  std::string s(80, ' ');
  s.replace(0, 16, "kinvis test cube");
  put<uint32_t>(s, 12);
  for (auto& t : kCubeTriangles) {
    for (int k = 0; k < 3; ++k) put<float>(s, 0.f);
    for (int i : t)
      for (float c : kCubeVertices[i]) put(s, c);
    put<uint16_t>(s, 0);
  }
  return s;
}

/// The cube's binary buffer for glTF: 8 float3 positions then 36 uint16 indices (168 bytes).
inline std::string cubeGltfBuffer() {
  std::string b;
  for (auto& v : kCubeVertices)
    for (float c : v) put(b, c);
  for (auto& t : kCubeTriangles)
    for (int i : t) put<uint16_t>(b, uint16_t(i));
  return b;
}

/// Standard base64 of bytes.
inline std::string base64(const std::string& bytes) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t n = uint8_t(bytes[i]) << 16 | uint8_t(bytes[i + 1]) << 8 | uint8_t(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out.push_back(a[(n >> (6 * k)) & 63]);
  }
  if (i + 1 == bytes.size()) {
    const uint32_t n = uint8_t(bytes[i]) << 16;
    out += std::string{a[n >> 18], a[(n >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const uint32_t n = uint8_t(bytes[i]) << 16 | uint8_t(bytes[i + 1]) << 8;
    out += std::string{a[n >> 18], a[(n >> 12) & 63], a[(n >> 6) & 63], '='};
  }
  return out;
}

/// glTF JSON for the cube drawn twice: translated by (5,0,0), and scaled by 2 under a parent node
/// translated by (0,0,-10). bufferUri empty means the GLB binary chunk.
inline std::string cubeGltfJson(const std::string& bufferUri) {
  const std::string uri = bufferUri.empty() ? "" : "\"uri\": \"" + bufferUri + "\", ";
  return R"({"asset": {"version": "2.0"}, "scene": 0,
  "scenes": [{"nodes": [0, 1]}],
  "nodes": [{"mesh": 0, "translation": [5, 0, 0]},
            {"translation": [0, 0, -10], "children": [2]},
            {"mesh": 0, "scale": [2, 2, 2]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
  "buffers": [{)" + uri + R"("byteLength": 168}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96, "target": 34962},
                  {"buffer": 0, "byteOffset": 96, "byteLength": 72, "target": 34963}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 1]},
                {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}]})";
}

/// The cube scene as a .gltf with the buffer embedded as a base64 data URI.
inline std::string cubeGltf() {
  return cubeGltfJson("data:application/octet-stream;base64," + base64(cubeGltfBuffer()));
}

/// The cube scene as a binary .glb container.
/// A binary glTF (GLB) file: the JSON and BIN chunks, each padded to 4 bytes, behind the header.
inline std::string glbContainer(std::string json, std::string bin) {
  while (json.size() % 4) json.push_back(' ');
  while (bin.size() % 4) bin.push_back('\0');
  std::string s = "glTF";
  put<uint32_t>(s, 2);
  put<uint32_t>(s, uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  put<uint32_t>(s, uint32_t(json.size()));
  s += "JSON" + json;
  put<uint32_t>(s, uint32_t(bin.size()));
  s.append("BIN\0", 4);
  return s + bin;
}

inline std::string cubeGlb() { return glbContainer(cubeGltfJson(""), cubeGltfBuffer()); }

}  // namespace kinvis::testfiles
