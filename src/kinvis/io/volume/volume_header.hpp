#pragma once
// Checks of a volume file's header before ITK trusts it (issue 18): ITK segfaults on an enormous
// spacing or origin, aborts on a non-finite one (vnl matrix inverse), and hangs on an absurd
// MetaImage NDims. Every bad header is an InputError naming the file, where, and what was expected.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/io/volume/volume_preflight.hpp"

namespace kinvis {

/// Limits on a volume's geometry, world units and voxels.
struct VolumeLimits {
  double minSpacing = 1e-9;  ///< smallest spacing accepted, world units per voxel
  double maxSpacing = 1e6;   ///< largest spacing accepted, world units per voxel
  double maxOrigin = 1e6;    ///< largest |origin| coordinate, world units (1e9 stalls the render)
  double orthonormalTol = 1e-3;     ///< largest |D^T D - I| entry of the direction matrix
  uint64_t maxVoxels = 1ull << 32;  ///< largest voxel count (16 GiB as float samples)
  uint64_t maxCompression =
      1100;  ///< voxels per stored byte a compressed file can hold (gzip: ~1032)
};

/// A header's geometry as read (any of the fields may be empty when the header omits it).
struct VolumeGeometry {
  int dimensions = 3;             ///< dimension count the header declares
  std::vector<double> sizes;      ///< samples per axis
  std::vector<double> spacing;    ///< world units per voxel, per axis
  std::vector<double> origin;     ///< world position of voxel 0
  std::vector<double> direction;  ///< 3x3, row-major, columns = world directions of the axes
};

/// Throws InputError(path, where, ...) unless the geometry has 3 dimensions, whole positive sizes
/// of at most limits.maxVoxels voxels, finite spacing in [minSpacing, maxSpacing], a finite origin
/// within maxOrigin and a finite, near-orthonormal direction matrix.
void checkVolumeGeometry(const std::string& path, const std::string& where, const VolumeGeometry& g,
                         const VolumeLimits& limits = {});

/// Throws InputError(path, where, ...) when `voxels` samples of at least one byte each cannot fit
/// in `storedBytes` bytes (times limits.maxCompression when compressed).
void checkVoxelsFitFile(const std::string& path, const std::string& where, double voxels,
                        uint64_t storedBytes, bool compressed, const VolumeLimits& limits = {});

/// Parses the header of a MetaImage (.mha .mhd), NRRD (.nrrd .nhdr), NIfTI-1 (.nii .nii.gz) or
/// VTK legacy (.vtk) file and checks its geometry and sizes against the file's length before ITK
/// opens it; walks a DICOM file's (.dcm) element lengths (checkDicomLengths); other files pass
/// unchecked. Throws InputError for a bad header. Returns where the samples are, as the header
/// says (for checkSamples once ITK has read the header; Unchecked where not known).
SampleLayout preflightVolumeHeader(const std::string& path, const VolumeLimits& limits = {});

/// The ITK reader (ImageIO class name) that reads a volume file, chosen by its extension (any
/// case): MetaImageIO for .mha .mhd, NrrdImageIO for .nrrd .nhdr, NiftiImageIO for .nii .nii.gz,
/// VTKImageIO for .vtk, GDCMImageIO for .dcm; empty for any other name. Only that reader is asked
/// whether it can read the file (a file it refuses is an InputError: "not a MetaImage header as
/// its extension says ..."): ITK's factory probe would ask every reader, and GDCM's asserts on
/// truncated DICOM streams.
std::string imageReaderName(const std::string& path);

/// The sample counts ITK reads from the header of a volume file (preflightVolumeHeader first; no
/// sample is read). Throws InputError for a bad header or a file not of its extension's format;
/// empty for an extension kinvis does not read with ITK, when ITK cannot read the header or the
/// file is not a 3-D scalar volume (readImageVolume then says why).
std::optional<Vec3i> readImageDims(const std::string& path);

}  // namespace kinvis
