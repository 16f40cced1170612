// Dispatch of volume inputs: builtin specs, raw files, and everything ITK reads.
#include "kinvis/io/load_volume.hpp"

#include <algorithm>
#include <filesystem>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_spec.hpp"
#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/io/volume/volume_header.hpp"

namespace kinvis {

bool isVolumeInput(const std::string& input, const RawVolumeOptions& raw) {
  if (raw.isRaw()) return true;
  if (isBuiltinSpec(input)) {
    try {
      return isBuiltinVolumeName(parseBuiltinSpec(input).name);
    } catch (const InputError&) {
      return false;
    }
  }
  std::string lower = input;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  for (const char* ext : {".nrrd", ".nhdr", ".nii", ".nii.gz", ".mha", ".mhd", ".vtk", ".raw", ".dcm"}) {
    const std::string e(ext);
    if (lower.size() >= e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0) return true;
  }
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
  if (raw.isRaw()) return readRawVolume(input, raw);
  std::error_code ec;
  if (!std::filesystem::exists(input, ec)) throw InputError(input, "", "file not found; expected a volume");
  if (input.size() > 4 && input.compare(input.size() - 4, 4, ".raw") == 0)
    throw InputError(input, "", "a headerless raw volume needs its dims X,Y,Z and sample type (e.g. u8) given");
  return readImageVolume(input);
}

}  // namespace kinvis
