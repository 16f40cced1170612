// glTF's JSON, checked before assimp parses it: assimp 5.2's glTF importers read past the end of
// a buffer on some malformed JSON (fuzz_mesh_gltf: a heap overflow in strncmp on 24 bytes of
// broken JSON, tests/io/regressions/gltf_broken_json_assimp_overflow.gltf). Only well-formed
// JSON with a glTF asset block goes on, and what assimp read is checked against the triangles
// the JSON declares afterwards: it drops some without a word.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/preflight.hpp"
#include "kinvis/io/quoted_text.hpp"

namespace kinvis::meshio {

namespace {

// The triangles the primitives of the scene assimp loads declare: TRIANGLES a third of the
// indices (or, without indices, of the positions), strips and fans two fewer, points and lines
// none. assimp reads only the meshes of nodes reachable from the scene (the default, else the
// first), each once. std::nullopt for what this does not follow: no scenes, an index or count
// of the wrong kind, an unknown mode; assimp then answers for the file alone.
std::optional<uint64_t> declaredTriangles(const std::string& path, const nlohmann::json& j, const std::string& where) {
  using json = nlohmann::json;
  auto whole = [](const json& v) { return v.is_number_integer() && v.get<int64_t>() >= 0; };
  auto item = [&](const json& parent, const char* array, const json& index) -> const json* {
    if (!whole(index) || !parent.contains(array) || !parent[array].is_array()) return nullptr;
    const json& a = parent[array];
    const auto i = index.get<uint64_t>();
    return i < a.size() && a[i].is_object() ? &a[i] : nullptr;
  };
  const json* scene = item(j, "scenes", j.contains("scene") ? j["scene"] : json(0u));
  if (!scene || !scene->contains("nodes") || !(*scene)["nodes"].is_array()) return std::nullopt;
  std::vector<uint64_t> stack, meshes;
  std::vector<bool> seen(j.contains("nodes") && j["nodes"].is_array() ? j["nodes"].size() : 0);
  for (const json& n : (*scene)["nodes"]) {
    if (!whole(n)) return std::nullopt;
    stack.push_back(n.get<uint64_t>());
  }
  while (!stack.empty()) {
    const uint64_t n = stack.back();
    stack.pop_back();
    const json* node = item(j, "nodes", json(n));
    if (!node) return std::nullopt;
    if (seen[n]) continue;  // assimp refuses a cycle itself
    seen[n] = true;
    if (node->contains("mesh")) {
      if (!whole((*node)["mesh"])) return std::nullopt;
      meshes.push_back((*node)["mesh"].get<uint64_t>());
    }
    if (node->contains("children")) {
      if (!(*node)["children"].is_array()) return std::nullopt;
      for (const json& c : (*node)["children"]) {
        if (!whole(c)) return std::nullopt;
        stack.push_back(c.get<uint64_t>());
      }
    }
  }
  std::sort(meshes.begin(), meshes.end());
  meshes.erase(std::unique(meshes.begin(), meshes.end()), meshes.end());
  uint64_t triangles = 0;
  for (const uint64_t m : meshes) {
    const json* mesh = item(j, "meshes", json(m));
    if (!mesh || !mesh->contains("primitives") || !(*mesh)["primitives"].is_array()) return std::nullopt;
    const json& primitives = (*mesh)["primitives"];
    for (size_t p = 0; p < primitives.size(); ++p) {
      const json& primitive = primitives[p];
      if (!primitive.is_object() || !primitive.contains("attributes") || !primitive["attributes"].is_object() ||
          !primitive["attributes"].contains("POSITION"))
        return std::nullopt;
      // assimp reads positions as floats whatever their type: quantized ones (KHR_mesh_quantization,
      // unsigned shorts) came out as the float of their bits, a shape 1e-38 across.
      if (const json* positions = item(j, "accessors", primitive["attributes"]["POSITION"]);
          positions && positions->contains("componentType") && (*positions)["componentType"] != json(5126))
        throw InputError(path, where, "mesh " + std::to_string(m) + " primitive " + std::to_string(p) +
                                          ": positions of componentType " + (*positions)["componentType"].dump() +
                                          " (quantized, KHR_mesh_quantization), which kinvis's glTF reader does not "
                                          "read; expected float positions (5126)");
      const json* accessor = item(j, "accessors", primitive.contains("indices") ? primitive["indices"]
                                                                                : primitive["attributes"]["POSITION"]);
      if (!accessor || !accessor->contains("count") || !whole((*accessor)["count"])) return std::nullopt;
      const auto count = (*accessor)["count"].get<uint64_t>();
      const json mode = primitive.contains("mode") ? primitive["mode"] : json(4u);
      if (!whole(mode)) return std::nullopt;
      switch (mode.get<uint64_t>()) {
        case 0: case 1: case 2: case 3: break;
        case 4:
          // assimp reads the whole triangles and drops the rest without a word.
          if (count % 3 != 0)
            throw InputError(path, where, "mesh " + std::to_string(m) + " primitive " + std::to_string(p) + ": " +
                                              std::to_string(count) + (primitive.contains("indices") ? " indices" : " positions") +
                                              " for triangles; expected a multiple of 3");
          triangles += count / 3;
          break;
        case 5: case 6: triangles += count >= 3 ? count - 2 : 0; break;
        default: return std::nullopt;
      }
    }
  }
  return triangles;
}

}  // namespace

std::optional<uint64_t> checkGltfJson(const std::string& path, const std::string& json, const std::string& where) {
  if (json.find('\0') != std::string::npos)
    throw InputError(path, where, "glTF JSON holds a NUL byte");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    if (const size_t colon = what.rfind(": "); colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(path, where, "glTF JSON is not well formed: " + what);
  }
  if (!j.is_object() || !j.contains("asset") || !j["asset"].is_object() ||
      !j["asset"].contains("version") || !j["asset"]["version"].is_string())
    throw InputError(path, where, "not glTF: no asset.version in the JSON");
  // An extension the file requires and assimp does not know is ignored by assimp, so the file
  // would be read as something else (EXT_meshopt_compression's buffers as plain ones).
  if (j.contains("extensionsRequired") && j["extensionsRequired"].is_array())
    for (const nlohmann::json& e : j["extensionsRequired"]) {
      const std::string name = e.is_string() ? e.get<std::string>() : e.dump();
      const bool known = name == "KHR_draco_mesh_compression" || name == "KHR_texture_transform" ||
                         name == "KHR_texture_basisu" || name == "KHR_lights_punctual" || name.rfind("KHR_materials_", 0) == 0;
      if (!known)
        throw InputError(path, where, "the file requires the glTF extension " + io::printable(name) +
                                          ", which kinvis's glTF reader does not support; expected a file without it "
                                          "(export with it off)");
    }
  return declaredTriangles(path, j, where);
}

std::optional<uint64_t> checkGltf(const std::string& path, const std::string& bytes) {
  return checkGltfJson(path, bytes, "");
}

std::optional<uint64_t> checkGlbJson(const std::string& path, const std::string& bytes) {
  // checkGlb has made sure the first chunk (JSON) lies inside the file.
  uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  std::string json = bytes.substr(20, length);
  while (!json.empty() && json.back() == '\0') json.pop_back();  // some writers pad with NULs, not spaces
  return checkGltfJson(path, json, "byte 20");
}

void checkGltfTriangles(const std::string& path, uint64_t declared, uint64_t read) {
  if (read < declared)
    throw InputError(path, "", "the primitives declare " + std::to_string(declared) + " triangles but " +
                                   std::to_string(declared - read) +
                                   " have an index beyond their primitive's POSITION accessor");
}

}  // namespace kinvis::meshio
