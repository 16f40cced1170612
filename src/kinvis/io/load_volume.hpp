#pragma once
// Volume input (issue 4 "Volumes in"): NRRD (.nrrd, .nhdr + detached data, gzip), NIfTI (.nii,
// .nii.gz), MetaImage (.mha, .mhd + .raw), a DICOM series (a directory) and VTK legacy structured
// points through ITK's image IO; headerless raw files given --dims and --type; builtin:NAME
// volumes. Every volume comes back as float values with world placement
// world = origin + direction * (index .* spacing), validated (no NaN/Inf).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// Sample type of a headerless raw file.
enum class RawSampleType { U8, I8, U16, I16, U32, I32, F32, F64 };

/// How to read a headerless raw file (API parameters dims, type, spacing, header_bytes, endian;
/// the command line's --dims ...). dims all 0 = the input is not raw.
struct RawVolumeOptions {
  Vec3i dims{0, 0, 0};                    ///< samples along x, y, z; each > 0 for a raw file
  RawSampleType type = RawSampleType::U8; ///< how each sample is stored
  Vec3d spacing{1, 1, 1};                 ///< world units per voxel along x, y, z
  size_t headerBytes = 0;                 ///< bytes to skip before the samples
  bool bigEndian = false;                 ///< byte order of multi-byte samples

  /// Whether the options describe a raw file (dims given).
  bool isRaw() const { return dims.x() > 0 || dims.y() > 0 || dims.z() > 0; }
};

/// The name of a sample type as options spell it: u8 i8 u16 i16 u32 i32 f32 f64.
const char* rawSampleTypeName(RawSampleType type);
/// Bytes per sample.
size_t rawSampleBytes(RawSampleType type);
/// A sample type from its name (rawSampleTypeNames); ParameterError("type", ...) for anything else.
RawSampleType parseRawSampleType(const std::string& name);
/// Every name a sample type is given by: u8 i8 u16 i16 u32 i32 f32 f64, then as `kinvis info`
/// prints a stored type, uint8 int8 uint16 int16 uint32 int32 float32 float64.
std::vector<std::string> rawSampleTypeNames();

/// Raw options as text, the way the command line and presets give them.
struct RawVolumeText {
  std::string dims;              ///< "X,Y,Z" samples; empty = not raw
  std::string type;              ///< u8 i8 u16 i16 u32 i32 f32 f64
  std::string spacing;           ///< "SX,SY,SZ"; empty = 1,1,1
  size_t headerBytes = 0;
  std::string endian = "little"; ///< little | big
};
/// Parses and checks raw options given as text; ParameterError("dims" | "type" | "spacing" |
/// "endian", ...) for a bad value, or for a type/spacing given without dims.
RawVolumeOptions parseRawVolumeOptions(const RawVolumeText& text);

/// True when input is a volume: a builtin volume name, a volume file extension (.nrrd .nhdr .nii
/// .nii.gz .mha .mhd .vtk .raw .dcm), a directory (DICOM series), or raw options are given.
bool isVolumeInput(const std::string& input, const RawVolumeOptions& raw = {});

/// Loads a builtin:NAME?... volume, a raw file (when raw.dims is set), or a file/directory through
/// ITK. Throws InputError(path, where, what) for missing, truncated, malformed or unsupported input
/// (non-scalar pixels, not 3-D, NaN/Inf samples, a size that does not match the raw dims).
ScalarVolume loadVolume(const std::string& input, const RawVolumeOptions& raw = {});

/// The sample counts of a volume input from its header or the raw dims alone, without reading a
/// sample (a volume whose fields exceed the memory budget is refused before it is loaded): raw
/// files (raw.dims), and the files ITK reads (MetaImage, NRRD, NIfTI, VTK: the header, after the
/// checks of preflightVolumeHeader). Empty where that is not known as cheaply (builtins, DICOM
/// directories, missing files, headers ITK cannot read): loadVolume then reports what it finds.
std::optional<Vec3i> volumeDimsFromHeader(const std::string& input, const RawVolumeOptions& raw = {});

/// Reads a headerless raw file as described by raw; ParameterError for dims or spacing that are
/// not positive and finite.
ScalarVolume readRawVolume(const std::string& path, const RawVolumeOptions& raw);

/// Reads a volume file or DICOM series directory through ITK (needs KINVIS_HAVE_VOLUME_IO).
ScalarVolume readImageVolume(const std::string& path);

/// Writes a volume through ITK, format by extension (.nrrd .nhdr .nii .nii.gz .mha .mhd .vtk) as
/// float samples; `compress` asks for gzip where the format has it. Written to a temporary name
/// and renamed. Throws InputError for an unknown extension or an unwritable path.
void writeImageVolume(const std::string& path, const ScalarVolume& volume, bool compress = false);

/// Writes a volume as a DICOM series of 2-D unsigned 16-bit slices (values rounded and clamped
/// to [0, 65535]) named slice0000.dcm... in directory dir (created).
void writeDicomSeries(const std::string& dir, const ScalarVolume& volume);

}  // namespace kinvis
