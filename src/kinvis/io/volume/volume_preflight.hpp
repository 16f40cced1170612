#pragma once
// Checks of volume files' samples before ITK reads them: some of ITK's readers fill a truncated
// file's missing samples with zeros, or a damaged compressed stream's with whatever memory held,
// instead of failing.
#include <cstddef>
#include <cstdint>
#include <string>

namespace kinvis {

/// Where and how a volume file stores its samples, as its header says. The header checks
/// (preflightVolumeHeader) read it from the fields they parse, so that the samples are found
/// exactly where the header's reader finds them.
struct SampleLayout {
  enum class Encoding {
    Unchecked,  ///< not known here (a list of data files, a compression NrrdIO inflates...)
    Binary,     ///< bytes as they are in memory
    Deflated,   ///< a zlib or gzip stream
    MetaText,   ///< numbers as text, read by MetaIO (BinaryData not true) or ITK's VTK reader
    NrrdText,   ///< numbers as text, read by NrrdIO (encoding ascii, text or txt)
  };
  Encoding encoding = Encoding::Unchecked;
  std::string file;            ///< the file holding the samples: the header's own, or a data file
  uint64_t start = 0;          ///< the byte of `file` they start at
  uint64_t length = 0;         ///< Deflated: the stream's stored bytes (0: to the end of the file)
  uint64_t before = 0;         ///< Deflated: bytes the stream holds before the samples (NIfTI's header)
  bool members = false;        ///< Deflated: gzip members that follow one another are one stream
  bool fromEnd = false;        ///< Binary: the samples end the file (MetaImage HeaderSize = -1)
  uint64_t sampleBytes = 0;    ///< Binary: bytes per stored sample, when not ITK's (NIfTI's bitpix)
  bool integer = false;        ///< NrrdText: an integer sample type
  std::string textReader;      ///< MetaText: the reader named in a message ("BinaryData = False")
};

/// Throws InputError(path, "byte N", ...) when the samples of `layout` are fewer than
/// `imageBytes` bytes (`samples` values of layout.sampleBytes where given), a compressed stream
/// does not inflate to that many bytes without an error, checksum included, or text samples are
/// not `samples` numbers as their reader takes them. imageBytes and samples: ITK's, from the
/// header.
void checkSamples(const std::string& path, const SampleLayout& layout, size_t imageBytes, size_t samples);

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
