// Headerless raw volumes: the classic 64^3 and 256x256x161 .raw data sets.
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "kinvis/core/error.hpp"
#include "kinvis/core/large_memory.hpp"
#include "kinvis/io/load_volume.hpp"

namespace kinvis {
namespace {

std::vector<double> parseTriple(const std::string& text, const std::string& parameter, bool integer) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v) || (integer && v != std::floor(v)))
      throw ParameterError(parameter, "", "expected three positive " +
                                              std::string(integer ? "integers" : "numbers") +
                                              " X,Y,Z, got '" + text + "'");
    // Bounded like a file header's fields (volume_header.hpp VolumeLimits): a size that does not
    // fit an int (fuzz_volume_raw: --dims 72,2666666666666666666,2, undefined behaviour in the
    // conversion) or a spacing no render can use.
    if (integer && v > 1048576)
      throw ParameterError(parameter, "", "at most 1048576 samples per axis, got '" + text + "'");
    if (!integer && (v < 1e-9 || v > 1e6))
      throw ParameterError(parameter, "", "spacings must lie in [1e-9, 1e6], got '" + text + "'");
    out.push_back(v);
  }
  if (out.size() != 3)
    throw ParameterError(parameter, "", "expected three comma-separated values X,Y,Z, got '" + text + "'");
  return out;
}

struct SampleTypeInfo {
  RawSampleType type;
  const char* name;      ///< as --type takes it
  const char* longName;  ///< as `kinvis info` prints a stored type; --type takes it too
  size_t bytes;
};
constexpr SampleTypeInfo kSampleTypes[] = {
    {RawSampleType::U8, "u8", "uint8", 1},     {RawSampleType::I8, "i8", "int8", 1},
    {RawSampleType::U16, "u16", "uint16", 2},  {RawSampleType::I16, "i16", "int16", 2},
    {RawSampleType::U32, "u32", "uint32", 4},  {RawSampleType::I32, "i32", "int32", 4},
    {RawSampleType::F32, "f32", "float32", 4}, {RawSampleType::F64, "f64", "float64", 8}};

const SampleTypeInfo& infoOf(RawSampleType type) {
  for (const SampleTypeInfo& t : kSampleTypes)
    if (t.type == type) return t;
  throw ParameterError("type", "", "unknown sample type");
}

template <class T>
void convert(const unsigned char* bytes, size_t n, bool swap, std::vector<float>& out) {
  resizeLarge(out, n);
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

const char* rawSampleTypeName(RawSampleType type) { return infoOf(type).name; }

size_t rawSampleBytes(RawSampleType type) { return infoOf(type).bytes; }

RawSampleType parseRawSampleType(const std::string& name) {
  for (const SampleTypeInfo& t : kSampleTypes)
    if (name == t.name || name == t.longName) return t.type;
  throw ParameterError("type", "", "expected one of u8 i8 u16 i16 u32 i32 f32 f64 (or uint8 ... float64), got '" + name + "'");
}

std::vector<std::string> rawSampleTypeNames() {
  std::vector<std::string> names;
  for (const SampleTypeInfo& t : kSampleTypes) names.push_back(t.name);
  for (const SampleTypeInfo& t : kSampleTypes) names.push_back(t.longName);
  return names;
}

RawVolumeOptions parseRawVolumeOptions(const RawVolumeText& text) {
  RawVolumeOptions raw;
  if (text.dims.empty()) {
    if (!text.type.empty()) throw ParameterError("type", "", "applies to raw volumes only; give dims X,Y,Z too");
    return raw;
  }
  const std::vector<double> d = parseTriple(text.dims, "dims", true);
  raw.dims = Vec3i(int(d[0]), int(d[1]), int(d[2]));
  if (!text.spacing.empty()) {
    const std::vector<double> s = parseTriple(text.spacing, "spacing", false);
    raw.spacing = Vec3d(s[0], s[1], s[2]);
  }
  raw.type = parseRawSampleType(text.type);
  if (text.endian != "little" && text.endian != "big")
    throw ParameterError("endian", "", "expected little or big, got '" + text.endian + "'");
  raw.bigEndian = text.endian == "big";
  raw.headerBytes = text.headerBytes;
  return raw;
}

ScalarVolume readRawVolume(const std::string& path, const RawVolumeOptions& raw) {
  if (!(raw.dims.minCoeff() > 0))
    throw ParameterError("dims", "", "expected three positive sample counts X,Y,Z");
  if (!(raw.spacing.minCoeff() > 0) || !raw.spacing.allFinite())
    throw ParameterError("spacing", "", "expected three positive, finite voxel sizes");
  const size_t bytesPer = rawSampleBytes(raw.type);
  const std::string typeName = rawSampleTypeName(raw.type);
  const std::string dimsText = std::to_string(raw.dims.x()) + "," + std::to_string(raw.dims.y()) + "," +
                               std::to_string(raw.dims.z());

  if (double(raw.dims.x()) * double(raw.dims.y()) * double(raw.dims.z()) > 4294967296.0)
    throw ParameterError("dims", "", "more than 2^32 voxels: '" + dimsText + "'");
  ScalarVolume v;
  v.dims = raw.dims;
  v.spacing = raw.spacing;
  v.source = path;
  v.storedType = infoOf(raw.type).longName;
  const size_t count = v.voxelCount();
  const size_t expected = raw.headerBytes + count * bytesPer;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", "file not found; expected a raw volume");
  const size_t actual = size_t(std::filesystem::file_size(path, ec));
  if (actual != expected)
    throw InputError(path, "", "file has " + std::to_string(actual) + " bytes, expected " +
                                   std::to_string(raw.headerBytes) + " header + " + dimsText + " x " +
                                   std::to_string(bytesPer) + " bytes (" + typeName + ") = " +
                                   std::to_string(expected));
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes(count * bytesPer);
  in.seekg(std::streamoff(raw.headerBytes));
  in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!in) throw InputError(path, "byte " + std::to_string(raw.headerBytes), "cannot read the samples");
  const bool swap = raw.bigEndian != (std::endian::native == std::endian::big);
  const unsigned char* b = bytes.data();
  switch (raw.type) {
    case RawSampleType::U8: convert<uint8_t>(b, count, swap, v.values); break;
    case RawSampleType::I8: convert<int8_t>(b, count, swap, v.values); break;
    case RawSampleType::U16: convert<uint16_t>(b, count, swap, v.values); break;
    case RawSampleType::I16: convert<int16_t>(b, count, swap, v.values); break;
    case RawSampleType::U32: convert<uint32_t>(b, count, swap, v.values); break;
    case RawSampleType::I32: convert<int32_t>(b, count, swap, v.values); break;
    case RawSampleType::F32: convert<float>(b, count, swap, v.values); break;
    case RawSampleType::F64: convert<double>(b, count, swap, v.values); break;
  }
  v.validate();
  return v;
}

}  // namespace kinvis
