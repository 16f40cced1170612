// Headerless raw volumes with their options. The input's first line is the options,
// "DIMS;TYPE;SPACING;HEADER_BYTES;ENDIAN" (e.g. "4,4,4;u16;1,1,2;0;big"), exactly as the command
// line would pass them; the rest is the file.
#include <cmath>
#include <sstream>
#include <vector>

#include "fuzz_common.hpp"
#include "kinvis/io/load_volume.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const size_t newline = all.find('\n');
  if (newline == std::string::npos) return 0;
  std::vector<std::string> fields;
  std::stringstream options(all.substr(0, newline));
  for (std::string f; std::getline(options, f, ';');) fields.push_back(f);
  fields.resize(5);
  kinvis::RawVolumeText text;
  text.dims = fields[0].empty() ? "1,1,1" : fields[0];
  text.type = fields[1];
  text.spacing = fields[2];
  char* end = nullptr;
  text.headerBytes = size_t(std::strtoull(fields[3].c_str(), &end, 10));
  if (!fields[4].empty()) text.endian = fields[4];
  const std::string path = kinvis::fuzz::writeInput(
      "input.raw", data + newline + 1, size - newline - 1);
  kinvis::fuzz::expectInputErrorOnly([&] {
    const kinvis::ScalarVolume v = kinvis::loadVolume(path, kinvis::parseRawVolumeOptions(text));
    for (float x : v.values)
      if (!std::isfinite(x)) std::abort();
  });
  return 0;
}
