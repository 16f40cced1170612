// glTF's JSON, checked before assimp parses it: assimp 5.2's glTF importers read past the end of
// a buffer on some malformed JSON (fuzz_mesh_gltf: a heap overflow in strncmp on 24 bytes of
// broken JSON, tests/io/regressions/gltf_broken_json_assimp_overflow.gltf). Only well-formed
// JSON with a glTF asset block goes on.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/preflight.hpp"

namespace kinvis::meshio {

void checkGltfJson(const std::string& path, const std::string& json, const std::string& where) {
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
}

void checkGltf(const std::string& path, const std::string& bytes) { checkGltfJson(path, bytes, ""); }

void checkGlbJson(const std::string& path, const std::string& bytes) {
  // checkGlb has made sure the first chunk (JSON) lies inside the file.
  uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  std::string json = bytes.substr(20, length);
  while (!json.empty() && json.back() == '\0') json.pop_back();  // some writers pad with NULs, not spaces
  checkGltfJson(path, json, "byte 20");
}

}  // namespace kinvis::meshio
