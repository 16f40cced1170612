#pragma once
// Checks of volume files' samples before ITK reads them: some of ITK's readers fill a truncated
// file's missing samples with zeros, or a damaged compressed stream's with whatever memory held,
// instead of failing.
#include <cstddef>
#include <string>

namespace kinvis {

/// Throws InputError(path, "byte N", ...) when an uncompressed .nrrd/.nhdr, .mha/.mhd, .nii or
/// binary .vtk file holds fewer than `imageBytes` bytes of samples after its header (a MetaImage
/// data file's after its HeaderSize), a MetaImage's compressed samples do not inflate to that
/// many bytes without an error, or its text samples (BinaryData = False) are fewer than
/// `samples` numbers.
void preflightVolumeFile(const std::string& path, size_t imageBytes, size_t samples);

/// Throws InputError(path, "byte N", ...) when a DICOM Part 10 file declares an element longer
/// than the rest of the file or of the item holding it (GDCM would allocate it first), ends
/// inside an element's header, in its file meta group or inside a sequence, has a meta element
/// whose VR DICOM does not define, or an undefined length on anything but a sequence or
/// encapsulated pixel data (GDCM asserts on these). Sequences and items are walked, nested up to
/// 32 deep. A Samples per Pixel other than 1, 3 or 4 is refused (GDCM asserts on it too). A
/// deflated data set is not followed.
void checkDicomLengths(const std::string& path);
/// checkDicomLengths on every regular file of a series directory.
void checkDicomDirectory(const std::string& dir);

}  // namespace kinvis
