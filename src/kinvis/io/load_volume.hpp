#pragma once
// Volume input (issue 4 "Volumes in"): NRRD (.nrrd, .nhdr + detached data, gzip), NIfTI (.nii,
// .nii.gz), MetaImage (.mha, .mhd + .raw), a DICOM series (a directory) and VTK legacy structured
// points through ITK's image IO; headerless raw files given --dims and --type; builtin:NAME
// volumes. Every volume comes back as float values with world placement
// world = origin + direction * (index .* spacing), validated (no NaN/Inf).
#include <cstddef>
#include <optional>
#include <string>

#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {

/// How to read a headerless raw file (the shared options --dims, --type, --spacing,
/// --header-bytes, --endian). dims empty = the input is not raw.
struct RawVolumeOptions {
  std::string dims;              ///< "X,Y,Z" samples
  std::string type;              ///< u8 i8 u16 i16 u32 i32 f32 f64
  std::string spacing;           ///< "SX,SY,SZ" world units per voxel; empty = 1,1,1
  size_t headerBytes = 0;        ///< bytes to skip before the samples
  std::string endian = "little"; ///< little | big
};

/// True when input is a volume: a builtin volume name, a volume file extension (.nrrd .nhdr .nii
/// .nii.gz .mha .mhd .vtk .raw .dcm), a directory (DICOM series), or raw options are given.
bool isVolumeInput(const std::string& input, const RawVolumeOptions& raw = {});

/// Loads a builtin:NAME?... volume, a raw file (when raw.dims is set), or a file/directory through
/// ITK. Throws InputError(path, where, what) for missing, truncated, malformed or unsupported input
/// (non-scalar pixels, not 3-D, NaN/Inf samples, a size that does not match --dims).
ScalarVolume loadVolume(const std::string& input, const RawVolumeOptions& raw = {});

/// The sample counts of a volume input from its header or --dims alone, without reading a sample
/// (issue 19: a volume whose fields exceed --max-memory is refused before it is loaded): raw
/// files (raw.dims), and the files ITK reads (MetaImage, NRRD, NIfTI, VTK: the header, after the
/// checks of preflightVolumeHeader). Empty where that is not known as cheaply (builtins, DICOM
/// directories, missing files, headers ITK cannot read): loadVolume then reports what it finds.
std::optional<Vec3i> volumeDimsFromHeader(const std::string& input, const RawVolumeOptions& raw = {});

/// Reads a headerless raw file as described by raw (raw.dims and raw.type required).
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
