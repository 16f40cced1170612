// GLB container checks before assimp: it trusts the chunk lengths and allocates whatever a corrupt
// JSON chunk length says (gigabytes for a 400-byte file), so lengths are checked here.
#include <cstdint>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/preflight.hpp"

namespace kinvis::meshio {

namespace {
uint32_t readU32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | uint8_t(b[at + i]);
  return v;
}
}  // namespace

void checkGlb(const std::string& path, const std::string& bytes) {
  const uint64_t size = bytes.size();
  if (size < 12 || bytes.compare(0, 4, "glTF") != 0)
    throw InputError(path, "byte 0", "not a GLB file; expected the 12-byte 'glTF' header");
  const uint32_t version = readU32(bytes, 4), length = readU32(bytes, 8);
  if (version != 2)
    throw InputError(path, "byte 4", "GLB version " + std::to_string(version) + "; expected 2 (glTF 2.0)");
  if (length > size)
    throw InputError(path, "byte " + std::to_string(size),
                     "truncated GLB: header declares " + std::to_string(length) + " bytes");
  uint64_t pos = 12;
  for (int chunk = 0; pos < length; ++chunk) {
    if (pos + 8 > length)
      throw InputError(path, "byte " + std::to_string(pos), "truncated GLB chunk header");
    const uint64_t chunkLength = readU32(bytes, pos);
    const std::string type = bytes.substr(pos + 4, 4);
    if (chunk == 0 && type != "JSON")
      throw InputError(path, "byte " + std::to_string(pos + 4), "first GLB chunk is not JSON");
    if (pos + 8 + chunkLength > length)
      throw InputError(path, "byte " + std::to_string(pos),
                       "GLB chunk " + std::to_string(chunk) + " declares " +
                           std::to_string(chunkLength) + " bytes, past the end of the file (" +
                           std::to_string(length) + " bytes)");
    pos += 8 + chunkLength;
  }
  if (pos == 12) throw InputError(path, "byte 12", "GLB has no JSON chunk");
}

}  // namespace kinvis::meshio
