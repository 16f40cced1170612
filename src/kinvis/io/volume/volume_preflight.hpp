#pragma once
// Length checks of uncompressed volume files before ITK reads them: some of ITK's readers fill a
// truncated file's missing samples with zeros instead of failing.
#include <cstddef>
#include <string>

namespace kinvis {

/// Throws InputError(path, "byte N", ...) when an uncompressed .nrrd/.nhdr, .mha/.mhd, .nii or
/// binary .vtk file holds fewer than `imageBytes` bytes of samples after its header.
void preflightVolumeFile(const std::string& path, size_t imageBytes);

/// Throws InputError(path, "byte N", ...) when a DICOM Part 10 file declares an element longer
/// than the rest of the file (GDCM would allocate it first), ends inside an element's header or
/// in its file meta group, or has a meta element whose VR DICOM does not define (GDCM asserts on
/// these). Files it cannot follow pass.
void checkDicomLengths(const std::string& path);
/// checkDicomLengths on every regular file of a series directory.
void checkDicomDirectory(const std::string& dir);

}  // namespace kinvis
