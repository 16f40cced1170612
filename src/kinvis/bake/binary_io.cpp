#include "kinvis/bake/binary_io.hpp"

#include <fstream>
#include <sstream>

namespace kinvis {

std::string readFileBytes(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, "", "cannot open for reading");
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw InputError(path, "", "read failed");
  return std::move(contents).str();
}

}  // namespace kinvis
