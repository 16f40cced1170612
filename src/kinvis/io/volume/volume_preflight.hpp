#pragma once
// Length checks of uncompressed volume files before ITK reads them: some of ITK's readers fill a
// truncated file's missing samples with zeros instead of failing.
#include <cstddef>
#include <string>

namespace kinvis {

/// Throws InputError(path, "byte N", ...) when an uncompressed .nrrd/.nhdr, .mha/.mhd, .nii or
/// binary .vtk file holds fewer than `imageBytes` bytes of samples after its header.
void preflightVolumeFile(const std::string& path, size_t imageBytes);

}  // namespace kinvis
