// Headerless raw volumes: the classic 64^3 and 256x256x161 .raw data sets.
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "kinvis/core/error.hpp"
#include "kinvis/io/load_volume.hpp"

namespace kinvis {
namespace {

std::vector<double> parseTriple(const std::string& text, const std::string& option, bool integer) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v) || (integer && v != std::floor(v)))
      throw InputError(option, "", "expected three positive " + std::string(integer ? "integers" : "numbers") +
                                       " X,Y,Z, got '" + text + "'");
    // Bounded like a file header's fields (volume_header.hpp VolumeLimits): a size that does not
    // fit an int (fuzz_volume_raw: --dims 72,2666666666666666666,2, undefined behaviour in the
    // conversion) or a spacing no render can use.
    if (integer && v > 1048576)
      throw InputError(option, "", "at most 1048576 samples per axis, got '" + text + "'");
    if (!integer && (v < 1e-9 || v > 1e6))
      throw InputError(option, "", "spacings must lie in [1e-9, 1e6], got '" + text + "'");
    out.push_back(v);
  }
  if (out.size() != 3)
    throw InputError(option, "", "expected three comma-separated values X,Y,Z, got '" + text + "'");
  return out;
}

template <class T>
void convert(const unsigned char* bytes, size_t n, bool swap, std::vector<float>& out) {
  out.resize(n);
  for (size_t i = 0; i < n; ++i) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes + i * sizeof(T), sizeof(T));
    if (swap)
      for (size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(b[k], b[sizeof(T) - 1 - k]);
    T v;
    std::memcpy(&v, b, sizeof(T));
    out[i] = float(v);
  }
}

}  // namespace

ScalarVolume readRawVolume(const std::string& path, const RawVolumeOptions& raw) {
  const std::vector<double> d = parseTriple(raw.dims, "--dims", true);
  const std::vector<double> s = raw.spacing.empty() ? std::vector<double>{1, 1, 1}
                                                    : parseTriple(raw.spacing, "--spacing", false);
  static const std::vector<std::pair<std::string, size_t>> types{
      {"u8", 1}, {"i8", 1}, {"u16", 2}, {"i16", 2}, {"u32", 4}, {"i32", 4}, {"f32", 4}, {"f64", 8}};
  size_t bytesPer = 0;
  for (const auto& [name, size] : types)
    if (raw.type == name) bytesPer = size;
  if (bytesPer == 0)
    throw InputError("--type", "", "expected one of u8 i8 u16 i16 u32 i32 f32 f64, got '" + raw.type + "'");
  if (raw.endian != "little" && raw.endian != "big")
    throw InputError("--endian", "", "expected little or big, got '" + raw.endian + "'");

  if (d[0] * d[1] * d[2] > 4294967296.0)
    throw InputError("--dims", "", "more than 2^32 voxels: '" + raw.dims + "'");
  ScalarVolume v;
  v.dims = Vec3i(int(d[0]), int(d[1]), int(d[2]));
  v.spacing = Vec3d(s[0], s[1], s[2]);
  v.source = path;
  const bool isFloat = raw.type[0] == 'f', isUnsigned = raw.type[0] == 'u';
  v.storedType = std::string(isFloat ? "float" : isUnsigned ? "uint" : "int") + std::to_string(8 * bytesPer);
  const size_t count = v.voxelCount();
  const size_t expected = raw.headerBytes + count * bytesPer;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "file not found; expected a raw volume");
  const size_t actual = size_t(std::filesystem::file_size(path, ec));
  if (actual != expected)
    throw InputError(path, "", "file has " + std::to_string(actual) + " bytes, expected " +
                                   std::to_string(raw.headerBytes) + " header + " + raw.dims + " x " +
                                   std::to_string(bytesPer) + " bytes (" + raw.type + ") = " +
                                   std::to_string(expected));
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes(count * bytesPer);
  in.seekg(std::streamoff(raw.headerBytes));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!in) throw InputError(path, "byte " + std::to_string(raw.headerBytes), "cannot read the samples");
  const bool swap = (raw.endian == "big") != (std::endian::native == std::endian::big);
  const unsigned char* b = bytes.data();
  if (raw.type == "u8") convert<uint8_t>(b, count, swap, v.values);
  else if (raw.type == "i8") convert<int8_t>(b, count, swap, v.values);
  else if (raw.type == "u16") convert<uint16_t>(b, count, swap, v.values);
  else if (raw.type == "i16") convert<int16_t>(b, count, swap, v.values);
  else if (raw.type == "u32") convert<uint32_t>(b, count, swap, v.values);
  else if (raw.type == "i32") convert<int32_t>(b, count, swap, v.values);
  else if (raw.type == "f32") convert<float>(b, count, swap, v.values);
  else convert<double>(b, count, swap, v.values);
  v.validate();
  return v;
}

}  // namespace kinvis
