#pragma once
// An 8-bit RGB image in memory, top row first: what the renderer reads back and sinks consume.
#include <cstdint>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// width x height RGB pixels, 3 bytes each, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;

  /// Pixel (x, y) as RGB in [0,1]; y = 0 is the top row.
  Vec3f at(int x, int y) const {
    const uint8_t* p = &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3];
    return Vec3f(p[0], p[1], p[2]) / 255.0f;
  }
};

/// Writes `image` as a PNG file atomically (temporary name, then rename). Throws InputError.
void writePng(const Image& image, const std::string& path);

}  // namespace kinvis
