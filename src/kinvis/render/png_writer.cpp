#include <stb_image_write.h>

#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/render/image.hpp"

namespace kinvis {

void writePng(const Image& image, const std::string& path) {
  AtomicFile file(path);
  if (!stbi_write_png(file.tempPath().c_str(), image.width, image.height, 3, image.rgb.data(),
                      image.width * 3))
    throw InputError(path, "", "cannot write PNG (disk full or no permission?)");
  file.commit();
}

}  // namespace kinvis
