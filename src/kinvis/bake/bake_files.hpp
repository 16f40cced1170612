#pragma once
// The binary files of a bake directory besides tracks.bin (docs/baking.md): the drawing mesh with
// its atlas coordinates, the surface particle textures, and the scalar volume a volume bake is
// played over. Each starts with its own magic and version (binary_io.hpp); decoding checks every
// size, so a truncated or inconsistent file is one InputError.
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/mesh/atlas.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// Surface particle textures: `layers` square R8 images of `size` texels, layer = level * frames
/// + frame, rows of texels in atlas v order.
struct TextureLayers {
  int size = 0;                ///< texels per side
  int frames = 0;              ///< loop length T
  int levels = 0;              ///< density levels L
  std::vector<uint8_t> texels; ///< levels * frames * size * size coverage values

  /// Layer index of (level, frame).
  int layer(int level, int frame) const { return level * frames + frame; }
  /// First texel of a layer.
  const uint8_t* data(int layer) const { return texels.data() + size_t(layer) * size_t(size) * size_t(size); }
  /// Mutable first texel of a layer.
  uint8_t* data(int layer) { return texels.data() + size_t(layer) * size_t(size) * size_t(size); }
};

/// atlas-mesh.bin contents.
std::string encodeAtlasMesh(const AtlasMesh& mesh);
/// Parses atlas-mesh.bin (indices in range, finite positions, uv in [0,1]).
AtlasMesh decodeAtlasMesh(std::string bytes, const std::string& source);

/// An oriented surface texture (Sec. VIII): one R8 atlas image, size*size texels, row-major.
struct SurfaceTextureImage {
  int size = 0;                ///< texels per side (the bake's atlas size)
  std::vector<uint8_t> texels; ///< size*size bytes
};
/// surface-texture.bin contents.
std::string encodeSurfaceTexture(const SurfaceTextureImage& image);
/// Parses surface-texture.bin (size in 1..16384, size^2 texels).
SurfaceTextureImage decodeSurfaceTexture(std::string bytes, const std::string& source);

/// Writes surface-frames.bin (streamed: the layers can be gigabytes). InputError when it fails.
void writeTextureLayers(const TextureLayers& layers, const std::string& path);
/// Reads surface-frames.bin, checking its header against its length.
TextureLayers readTextureLayers(const std::string& path);

/// volume.bin contents (dims, spacing, origin, direction, float samples).
std::string encodeScalarVolume(const ScalarVolume& volume);
/// Parses volume.bin and validates the volume.
ScalarVolume decodeScalarVolume(std::string bytes, const std::string& source);

/// Mean absolute difference of two equally long byte images, in [0, 255].
double meanAbsDifference(const uint8_t* a, const uint8_t* b, size_t count);

/// The image-space seam measure of a looped sequence of byte images (Sec. V-A): the difference
/// between the last and first frame against the typical difference between consecutive frames.
struct SeamMeasure {
  double seam = 0;         ///< meanAbsDifference(frame T-1, frame 0)
  double consecutive = 0;  ///< median of meanAbsDifference(frame f, f+1), f < T-1
  double ratio = 0;        ///< seam / consecutive (about 1: the loop has no visible jump)
};

/// Seam measure of `frames` images of `count` bytes each, stored one after the other.
SeamMeasure measureSeam(const uint8_t* images, size_t count, int frames);

}  // namespace kinvis
