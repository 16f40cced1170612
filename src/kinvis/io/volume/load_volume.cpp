// Dispatch of volume inputs: builtin specs, raw files, and everything ITK reads.
#include "kinvis/io/load_volume.hpp"

#include <algorithm>
#include <filesystem>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/volume/byte_order.hpp"
#include "kinvis/io/volume/volume_header.hpp"

namespace kinvis {

namespace {

// Whether `path` ends with `extension` (lower case), in any case.
bool hasExtension(const std::string& path, const std::string& extension) {
  if (path.size() < extension.size()) return false;
  std::string tail = path.substr(path.size() - extension.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return tail == extension;
}

// What a user can change where a file's samples look byte-swapped, by how its byte order is given.
std::string byteOrderRemedy(const std::string& input) {
  const auto endsWith = [&](const char* extension) { return hasExtension(input, extension); };
  if (endsWith(".vtk")) return "VTK legacy binary files are big-endian; this one may have been written little-endian";
  if (endsWith(".mha") || endsWith(".mhd")) return "check the header's BinaryDataByteOrderMSB (True: big-endian)";
  if (endsWith(".nrrd") || endsWith(".nhdr")) return "check the header's endian field";
  return "check how the file was written";
}

}  // namespace

bool isVolumeInput(const std::string& input, const RawVolumeOptions& raw) {
  if (raw.isRaw()) return true;
  if (isBuiltinSpec(input)) {
    try {
      return isBuiltinVolumeName(parseBuiltinSpec(input).name);
    } catch (const InputError&) {
      return false;
    }
  }
  for (const char* ext : {".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd", ".vtk", ".raw", ".dcm"})
    if (hasExtension(input, ext)) return true;
  std::error_code ec;
  return std::filesystem::is_directory(input, ec);
}

std::optional<Vec3i> volumeDimsFromHeader(const std::string& input, const RawVolumeOptions& raw) {
  if (isBuiltinSpec(input)) return std::nullopt;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(input, ec)) return std::nullopt;
  if (raw.isRaw()) return raw.dims;  // readRawVolume reports dims that are not positive
  return readImageDims(input);
}

ScalarVolume loadVolume(const std::string& input, const RawVolumeOptions& raw) {
  if (isBuiltinSpec(input)) return makeBuiltinVolume(parseBuiltinSpec(input));
  if (raw.isRaw()) {
    ScalarVolume v = readRawVolume(input, raw);
    const std::string other = raw.bigEndian ? "little" : "big";
    warnIfByteSwapped(v, "was it written " + other + "-endian (" + log::spelled("endian") + " " + other + ")?");
    return v;
  }
  std::error_code ec;
  if (!std::filesystem::exists(input, ec)) throw InputError(input, "", "file not found; expected a volume");
  if (hasExtension(input, ".raw"))
    throw InputError(input, "", "a headerless raw volume needs its dims X,Y,Z and sample type (e.g. u8) given");
  ScalarVolume v = readImageVolume(input);
  warnIfByteSwapped(v, byteOrderRemedy(input));
  return v;
}

}  // namespace kinvis
