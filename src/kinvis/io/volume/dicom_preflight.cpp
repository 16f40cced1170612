// DICOM element lengths, checked before GDCM reads a file: GDCM allocates (and clears) whatever
// length an element declares, so a 1 KB file declaring a 3 GB element took half a minute to be
// refused (fuzz_volume_dicom; tests/io/regressions/dicom_element_length_huge/). The walk covers
// the file meta group (explicit VR) and the data set in explicit or implicit VR little endian,
// and stops, accepting, at anything it does not follow (an undefined length, big endian,
// deflate): it only refuses a defined length that runs past the end of the file, and a file that
// ends where GDCM asserts (inside an element's header, or in the file meta group). Files without
// the Part 10 preamble, which GDCM also reads, are walked from byte 0 when their first element
// is in group 0000, 0002 or 0008, as a DICOM stream's first element is; any other file (a README
// beside the slices) starts with a group no DICOM stream starts with and is left to GDCM.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "kinvis/core/error.hpp"
#include "kinvis/io/volume/volume_preflight.hpp"

namespace kinvis {

namespace {

uint16_t u16(const std::string& b, size_t at) {
  uint16_t v;
  std::memcpy(&v, b.data() + at, 2);
  return v;
}
uint32_t u32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

bool longVr(const std::string& vr) {
  for (const char* l : {"OB", "OW", "OF", "OD", "OL", "OV", "SQ", "UT", "UN", "UC", "UR", "SV", "UV"})
    if (vr == l) return true;
  return false;
}

bool isVr(const std::string& vr) {
  return vr.size() == 2 && vr[0] >= 'A' && vr[0] <= 'Z' && vr[1] >= 'A' && vr[1] <= 'Z';
}

/// One of the value representations DICOM defines (isVr: two capitals, which GDCM reads as one).
bool isKnownVr(const std::string& vr) {
  static const std::string known =
      "AE AS AT CS DA DS DT FL FD IS LO LT OB OD OF OL OV OW PN SH SL SQ SS ST SV TM UC UI UL UN UR US UT UV";
  return isVr(vr) && known.find(vr) != std::string::npos;
}

}  // namespace

void checkDicomLengths(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string b = ss.str();
  size_t pos = 0;
  bool explicitVr = true;  // the meta group is explicit; the data set's syntax decides after
  bool metaDone = false;
  if (b.size() >= 132 && b.compare(128, 4, "DICM") == 0) {
    pos = 132;
  } else {
    if (b.size() < 4) return;
    const uint16_t first = u16(b, 0);
    if (first != 0x0000 && first != 0x0002 && first != 0x0008) return;
    // Without a meta group the stream's own first element tells explicit from implicit VR.
    if (first == 0x0008) metaDone = true, explicitVr = isVr(b.substr(4, 2));
  }
  std::string syntax;
  bool seenMeta = false;
  while (true) {
    // GDCM asserts (abort, in the release program too) where the stream ends inside an element's
    // header, and where it ends in the file meta group, right after its last element included: it
    // reads one tag past the group (fuzz_volume_mhd: DICM at byte 128 and 2 bytes). A data set
    // may end with up to 3 stray bytes: GDCM stops at a tag it cannot read.
    const size_t left = b.size() - pos;
    if (left < 4) {
      if (metaDone) return;
      throw InputError(path, "byte " + std::to_string(b.size()),
                       "the file ends in its DICOM file meta group: expected the data set after it");
    }
    const uint16_t group = u16(b, pos);
    if (group == 0xFFFE) return;  // items and delimiters: nested data, not followed
    // The meta group is group 0002; a command group (0000) may come before it, not after
    // (fuzz_volume_dicom: group 0000 elements after the meta group stopped the walk, and a 1.2 GB
    // length after them, in the implicit VR data set, went unseen: GDCM allocated it).
    if (group == 0x0002) seenMeta = true;
    if (!metaDone && (group > 0x0002 || (group < 0x0002 && seenMeta))) {
      metaDone = true;
      // Implicit VR little endian is 1.2.840.10008.1.2 exactly; explicit LE ...1.2.1; others stop.
      while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
      if (syntax == "1.2.840.10008.1.2") explicitVr = false;
      else if (syntax != "1.2.840.10008.1.2.1" && !syntax.empty()) return;
    }
    const std::string vr = b.substr(pos + 4, std::min<size_t>(2, left - 4));
    const size_t headerBytes = explicitVr && isVr(vr) && longVr(vr) ? 12 : 8;
    if (left < headerBytes)
      throw InputError(path, "byte " + std::to_string(pos),
                       "the file ends inside the header of a DICOM element (" + std::to_string(left) +
                           " of its " + std::to_string(headerBytes) + " bytes)");
    // Two capitals that are no VR in the meta group make GDCM assert (fuzz_volume_dicom: `OH`).
    if (!metaDone && explicitVr && isVr(vr) && !isKnownVr(vr))
      throw InputError(path, "byte " + std::to_string(pos),
                       "DICOM file meta element with VR '" + vr + "', which DICOM does not define");
    uint64_t length = 0;
    size_t header = 0;
    if (explicitVr) {
      if (!isVr(vr)) {
        // Not explicit after all: GDCM then reads the element as implicit VR (its "compat" mode,
        // fuzz_volume_dicom: a 4 GB meta-group length), so that length must fit too, and so
        // must those of the implicit elements after it (fuzz_volume_dicom: a meta group with no
        // transfer syntax, group 0000 elements without a VR, then a 1.1 GB length GDCM
        // allocated).
        if (pos + 8 + uint64_t(u32(b, pos + 4)) > b.size())
          throw InputError(path, "byte " + std::to_string(pos),
                           "DICOM element without a VR declares " + std::to_string(u32(b, pos + 4)) +
                               " bytes, past the end of the file (" + std::to_string(b.size()) + " bytes)");
        explicitVr = false;
        metaDone = true;
        pos += 8 + size_t(u32(b, pos + 4));
        continue;
      }
      if (longVr(vr)) {
        length = u32(b, pos + 8), header = 12;
      } else {
        length = u16(b, pos + 6), header = 8;
      }
    } else {
      length = u32(b, pos + 4), header = 8;
    }
    if (length == 0xFFFFFFFFu) return;  // undefined length (sequences, encapsulated pixels)
    if (pos + header + length > b.size())
      throw InputError(path, "byte " + std::to_string(pos),
                       "DICOM element (" + std::to_string(group) + "," + std::to_string(u16(b, pos + 2)) +
                           ") declares " + std::to_string(length) + " bytes, past the end of the file (" +
                           std::to_string(b.size()) + " bytes)");
    if (group == 0x0002 && u16(b, pos + 2) == 0x0010) syntax = b.substr(pos + header, size_t(length));
    pos += header + size_t(length);
  }
}

void checkDicomDirectory(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file(ec)) checkDicomLengths(e.path().string());
}

}  // namespace kinvis
