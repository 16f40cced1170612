// DICOM element lengths, checked before GDCM reads a file: GDCM allocates (and clears) whatever
// length an element declares, so a 1 KB file declaring a 3 GB element took half a minute to be
// refused (fuzz_volume_dicom; tests/io/regressions/dicom_element_length_huge/). The walk covers
// the file meta group (explicit or implicit VR) and the data set in explicit or implicit VR
// little endian or explicit VR big endian, sequences and their items included, and stops,
// accepting, at a deflated data set. It refuses a defined length that runs past the end of the file
// (or of the item or sequence holding it), an undefined length where DICOM allows none, and a
// file that ends where GDCM asserts (inside an element's header, in the file meta group, inside
// a sequence). Files without the Part 10 preamble, which GDCM also reads, are walked from byte 0
// in the syntax GDCM takes from their first element (startWithoutPreamble); a file GDCM takes
// for no DICOM at all (a README beside the slices, which holds no NUL bytes) is left to it.
#include <gdcmDicts.h>
#include <gdcmDirectionCosines.h>
#include <gdcmGlobal.h>
#include <gdcmTag.h>
#include <gdcmVR.h>
#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "kinvis/core/error.hpp"
#include "kinvis/io/volume/volume_preflight.hpp"

namespace kinvis {

namespace {

constexpr uint32_t kUndefinedLength = 0xFFFFFFFFu;
constexpr const char* kRleLossless = "1.2.840.10008.1.2.5";
/// Sequences inside items inside sequences, at most this deep (DICOM sets no limit; structured
/// reports nest a few levels; the walk and GDCM both recurse once per level).
constexpr int kMaxSequenceDepth = 32;

/// Little endian unless `big` (explicit VR big endian data sets).
uint16_t u16(const std::string& b, size_t at, bool big = false) {
  const auto byte = [&](size_t i) { return uint16_t(uint8_t(b[at + i])); };
  return big ? uint16_t(byte(0) << 8 | byte(1)) : uint16_t(byte(1) << 8 | byte(0));
}
uint32_t u32(const std::string& b, size_t at, bool big = false) {
  return big ? uint32_t(u16(b, at, true)) << 16 | u16(b, at + 2, true) : uint32_t(u16(b, at + 2)) << 16 | u16(b, at);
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

/// A tag as DICOM writes it: (0000,009C).
std::string tagName(uint16_t group, uint16_t element) {
  char s[16];
  std::snprintf(s, sizeof s, "(%04X,%04X)", unsigned(group), unsigned(element));
  return s;
}

constexpr uint16_t kItemGroup = 0xFFFE;
constexpr uint16_t kItem = 0xE000, kItemEnd = 0xE00D, kSequenceEnd = 0xE0DD;

/// Sequences and their items, the parts of a data set a flat walk cannot step over: an
/// undefined length is legal only on a sequence (SQ, or UN holding one, PS3.5 6.2.2) and on
/// encapsulated pixel data (7FE0,0010), which end at a delimiter, not at a length (fuzz_volume_
/// dicom: GDCM asserted on an OL element of undefined length).
std::string photometricAsGdcmReadsIt(const std::string& text);

class NestedWalk {
 public:
  NestedWalk(const std::string& path, const std::string& b) : path_(path), b_(b) {}

  /// Whether the data set is explicit VR big endian (its byte order, items and delimiters too).
  bool big = false;

  /// The pixel attributes of the data set's top level that GDCM's RLE decoder trusts, each as
  /// first given (PS3.3 C.7.6.3).
  struct PixelModule {
    std::optional<unsigned> samples, planar, rows, columns, bitsAllocated, bitsStored;
    std::optional<std::string> photometric, frames;  // as GDCM compares them: to a NUL, spaces trimmed
    size_t photometricAt = 0, bitsStoredAt = 0;       // where those elements start
  };
  PixelModule image;

  /// What an item of a sequence holds that GDCM's reader of an icon image (0088,0200) asserts on.
  struct ItemSeen {
    std::optional<std::string> photometric;
    bool segmentedLut = false;
    uint32_t entries[3] = {0, 0, 0}, bits[3] = {0, 0, 0};  // of the descriptors (0028,1101-1103)
    bool hasDescriptor[3] = {false, false, false};
    std::optional<uint64_t> lutBytes[3];  // of (0028,1201-1203)
  };
  /// The fragments (start and length) of the top level's encapsulated pixel data, the Basic
  /// Offset Table first; empty when there is none.
  std::vector<std::pair<size_t, size_t>> pixelFragments;
  /// The top level's Recognition Code (0008,0010) as its bytes, where it starts, and whether a
  /// SOP Class UID (0008,0016) with a value is there: what decides whether GDCM reads the file
  /// as ACR-NEMA (checkAcrNemaRecognitionCode).
  std::optional<std::string> recognitionCode;
  size_t recognitionCodeAt = 0;
  bool sopClass = false;

  /// The value of the element (group,element) at `start` with VR `vr` ("" in implicit VR) and
  /// `length`, starting at `at` and bounded by `end`; returns the position after it.
  size_t value(uint16_t group, uint16_t element, const std::string& vr, uint64_t length, size_t start, size_t at,
               size_t end, bool explicitVr, int depth) {
    const std::string tag = tagName(group, element);
    if (!vr.empty()) checkImageAttributeVr(group, element, vr, start);
    const bool pixels = group == 0x7FE0 && element == 0x0010;
    if (length == kUndefinedLength) {
      if (pixels && (vr.empty() || vr == "OB" || vr == "OW")) return fragments(tag, at, end, depth == 0);
      if (depth == 0 && (vr.empty() || vr == "UN")) checkSequenceIsText(group, element, start);
      // In implicit VR an undefined length is a sequence; explicit UN of undefined length is a
      // sequence encoded in implicit VR (PS3.5 6.2.2).
      if (vr.empty() || vr == "SQ") return sequence(tag, at, end, true, explicitVr, depth + 1);
      if (vr == "UN") return sequence(tag, at, end, true, false, depth + 1);
      throw InputError(path_, "byte " + std::to_string(start),
                       "DICOM element " + tag + " with VR " + vr +
                           " has an undefined length: only a sequence or encapsulated pixel data may");
    }
    if (at + length > end)
      throw InputError(path_, "byte " + std::to_string(start),
                       "DICOM element " + tag + " declares " + std::to_string(length) + " bytes, past the end of " +
                           (end == b_.size() ? "the file (" + std::to_string(b_.size()) + " bytes)"
                                             : "the item or sequence holding it (byte " + std::to_string(end) + ")"));
    if (vr == "SQ") sequence(tag, at, at + size_t(length), false, explicitVr, depth + 1);
    // GDCM asserts on a Samples per Pixel other than 1, 3 or 4 (fuzz_volume_dicom: 260), in the
    // image and in an icon image inside a sequence alike.
    if (group == 0x0028 && element == 0x0002 && length > 0) {
      const unsigned samples = length >= 2 ? u16(b_, at, big) : 0;
      if (samples != 1 && samples != 3 && samples != 4)
        throw InputError(path_, "byte " + std::to_string(start),
                         "DICOM Samples per Pixel (0028,0002) is " +
                             (length >= 2 ? std::to_string(samples) : "cut to 1 byte") + ": expected 1, 3 or 4");
    }
    if (group == 0x0028 && depth == 0 && length > 0) noteImageAttribute(element, start, at, size_t(length));
    if (depth == 0 && length > 0 && ((group == 0x0028 && (element == 0x0030 || element == 0x1052 || element == 0x1053)) ||
                                     (group == 0x0020 && (element == 0x0032 || element == 0x0037)))) {
      const uint32_t key = uint32_t(group) << 16 | element;
      if (std::find(geometrySeen_.begin(), geometrySeen_.end(), key) == geometrySeen_.end()) {
        geometrySeen_.push_back(key);  // GDCM reads the first of two
        checkGeometryValue(group, element, start, at, size_t(length));
      }
    }
    if (group == 0x0028 && !items_.empty()) noteItemAttribute(items_.back(), element, at, size_t(length));
    if (group == 0x0008 && element == 0x0016 && length > 0 && depth == 0) sopClass = true;
    // GDCM asserts unless a Recognition Code (of an ACR-NEMA file) names ACR-NEMA or MIPS 2.0
    // (found by hand after the Samples per Pixel finding); checkAcrNemaRecognitionCode has more.
    if (group == 0x0008 && element == 0x0010 && length > 0 && depth == 0) {
      const std::string code = b_.substr(at, size_t(length));
      if (!recognitionCode) recognitionCode = code, recognitionCodeAt = start;
      if (code.rfind("ACR-NEMA", 0) != 0 && code.rfind("ACRNEMA", 0) != 0 && code.rfind("MIPS 2.0", 0) != 0)
        throw InputError(path_, "byte " + std::to_string(start),
                         "DICOM Recognition Code (0008,0010) is neither ACR-NEMA nor MIPS 2.0");
    }
    return at + size_t(length);
  }

 private:
  /// Items up to `end` (a defined length) or up to the sequence delimiter.
  size_t sequence(const std::string& tag, size_t pos, size_t end, bool undefined, bool explicitVr, int depth) {
    if (depth > kMaxSequenceDepth)
      throw InputError(path_, "byte " + std::to_string(pos),
                       "DICOM sequences nested more than " + std::to_string(kMaxSequenceDepth) + " deep");
    while (undefined || pos < end) {
      const auto [group, element] = itemHeader(tag, pos, end, "sequence");
      if (undefined && element == kSequenceEnd) return delimiterEnd(tag, pos);
      if (element != kItem)
        throw InputError(path_, "byte " + std::to_string(pos),
                         "expected an item (FFFE,E000) in the sequence " + tag + ", found " + tagName(group, element));
      const uint32_t length = u32(b_, pos + 4, big);
      const size_t itemAt = pos;
      items_.emplace_back();
      if (length == kUndefinedLength) {
        pos = dataSet(pos + 8, end, true, explicitVr, depth);
      } else {
        if (pos + 8 + uint64_t(length) > end)
          throw InputError(path_, "byte " + std::to_string(pos),
                           "an item of the DICOM sequence " + tag + " declares " + std::to_string(length) +
                               " bytes, past the end of the sequence or file (byte " + std::to_string(end) + ")");
        dataSet(pos + 8, pos + 8 + size_t(length), false, explicitVr, depth);
        pos += 8 + size_t(length);
      }
      const ItemSeen seen = items_.back();
      items_.pop_back();
      if (tag == "(0088,0200)") checkIconImage(seen, itemAt);
    }
    return pos;
  }

  /// The fragments of encapsulated pixel data: items of defined length, then the delimiter. The
  /// image's own (`image`: the top level's first) are kept in pixelFragments.
  size_t fragments(const std::string& tag, size_t pos, size_t end, bool image) {
    if (image && !pixelFragments.empty()) image = false;
    while (true) {
      const auto [group, element] = itemHeader(tag, pos, end, "encapsulated pixel data");
      if (element == kSequenceEnd) {
        // The image's encapsulated pixel data begins with its Basic Offset Table item, empty or
        // not (PS3.5 A.4). Without any item GDCM cannot decode it, and with bytes after it, it
        // reads the file again with 16-bit lengths and asserts (fuzz_volume_dicom, an abort in
        // the release program too: tests/io/regressions/dicom_vr16_reread_gdcm_assert/).
        if (image && pixelFragments.empty())
          throw InputError(path_, "byte " + std::to_string(pos),
                           "the image's encapsulated pixel data " + tag +
                               " has no items: expected its Basic Offset Table item (FFFE,E000), then the fragments");
        // After the table, one fragment or more hold the frames (PS3.5 A.4); GDCM asserted
        // asking for the first of none (fuzz_volume_dicom: a JPEG 2000 codestream as the only
        // item, which is the table: tests/io/regressions/dicom_pixel_data_table_only_gdcm_assert/).
        if (image && pixelFragments.size() == 1)
          throw InputError(path_, "byte " + std::to_string(pos),
                           "the image's encapsulated pixel data " + tag +
                               " has its Basic Offset Table item and no fragment after it: expected the compressed frames");
        return delimiterEnd(tag, pos);
      }
      const uint32_t length = u32(b_, pos + 4, big);
      if (element != kItem || length == kUndefinedLength)
        throw InputError(path_, "byte " + std::to_string(pos),
                         "expected a pixel data fragment (an item of defined length) in " + tag + ", found " +
                             tagName(group, element) + (element == kItem ? " of undefined length" : ""));
      if (pos + 8 + uint64_t(length) > end)
        throw InputError(path_, "byte " + std::to_string(pos),
                         "a pixel data fragment declares " + std::to_string(length) +
                             " bytes, past the end of the file (" + std::to_string(b_.size()) + " bytes)");
      if (image) pixelFragments.emplace_back(pos + 8, size_t(length));
      pos += 8 + size_t(length);
    }
  }

  /// GDCM reads the attributes of the image it makes with a type fixed by their dictionary VR,
  /// and asserts (abort, the release program too) where an explicit VR data set gives another
  /// VR than that or UN (fuzz_volume_dicom: Rescale Intercept (0028,1052) with VR UR; the ACR-NEMA
  /// Image Dimensions (0028,0005) with another).
  void checkImageAttributeVr(uint16_t group, uint16_t element, const std::string& vr, size_t start) const {
    struct Attribute {
      uint16_t group, element;
      const char* vrs;  // the VRs GDCM takes, with UN
    };
    static const Attribute kAttributes[] = {
        {0x0008, 0x0008, "CS"},    {0x0008, 0x0016, "UI"},    {0x0008, 0x0060, "CS"},    {0x0018, 0x0050, "DS"},
        {0x0018, 0x0088, "DS"},    {0x0018, 0x1164, "DS"},    {0x0018, 0x602C, "FD"},    {0x0018, 0x602E, "FD"},
        {0x0020, 0x000D, "UI"},    {0x0020, 0x000E, "UI"},    {0x0020, 0x0011, "IS"},    {0x0020, 0x0013, "IS"},
        {0x0020, 0x0032, "DS"},    {0x0020, 0x0037, "DS"},    {0x0020, 0x0052, "UI"},    {0x0028, 0x0002, "US"},
        {0x0028, 0x0004, "CS"},    {0x0028, 0x0005, "SS US"}, {0x0028, 0x0006, "US"},    {0x0028, 0x0012, "US"},    {0x0028, 0x0008, "IS"},    {0x0028, 0x0009, "AT"},
        {0x0028, 0x0010, "US"},    {0x0028, 0x0011, "US"},    {0x0028, 0x0030, "DS"},    {0x0028, 0x0034, "IS"},
        {0x0028, 0x0100, "US"},    {0x0028, 0x0101, "US"},    {0x0028, 0x0102, "US"},    {0x0028, 0x0103, "US"},
        {0x0028, 0x0106, "US SS"}, {0x0028, 0x0107, "US SS"}, {0x0028, 0x0120, "US SS"}, {0x0028, 0x1050, "DS"},
        {0x0028, 0x1051, "DS"},    {0x0028, 0x1052, "DS"},    {0x0028, 0x1053, "DS"},    {0x0028, 0x1054, "LO"},
        {0x0028, 0x1101, "US SS"}, {0x0028, 0x1102, "US SS"}, {0x0028, 0x1103, "US SS"}, {0x0028, 0x1201, "OW"},
        {0x0028, 0x1202, "OW"},    {0x0028, 0x1203, "OW"},    {0x0028, 0x1221, "OW"},    {0x0028, 0x1222, "OW"},
        {0x0028, 0x1223, "OW"},    {0x0028, 0x2110, "CS"},    {0x7FE0, 0x0010, "OB OW"},
    };
    if (vr == "UN") return;
    for (const Attribute& a : kAttributes) {
      if (a.group != group || a.element != element) continue;
      if (std::string(a.vrs).find(vr) == std::string::npos)
        throw InputError(path_, "byte " + std::to_string(start),
                         "DICOM element " + tagName(group, element) + " has VR " + vr + ": expected " +
                             std::string(a.vrs) + " (or UN)");
      return;
    }
  }

  /// ITK turns each public element of the top level into text for its metadata, with the VR of
  /// GDCM's dictionary where the file gives none (implicit VR, or UN), and GDCM asserts (abort,
  /// the release program too) where that VR is a text one and the value a sequence of items
  /// (found by hand after the ACR-NEMA finding: Study Date (0008,0020), Image Position
  /// (0020,0032), Photometric Interpretation... of undefined length, each an abort).
  void checkSequenceIsText(uint16_t group, uint16_t element, size_t start) const {
    if (group % 2 != 0) return;  // private: ITK leaves those out
    const gdcm::VR vr = gdcm::Global::GetInstance().GetDicts().GetPublicDict().GetDictEntry(gdcm::Tag(group, element)).GetVR();
    if (vr == gdcm::VR::INVALID || !(vr & gdcm::VR::VRASCII)) return;
    throw InputError(path_, "byte " + std::to_string(start),
                     "DICOM element " + tagName(group, element) + " is a sequence of items (an undefined length), but DICOM makes it " +
                         gdcm::VR::GetVRString(vr) + ", a text: expected its value");
  }

  /// A text value as GDCM compares it: up to a NUL, spaces trimmed.
  std::string codeString(size_t at, size_t length) const {
    std::string t = b_.substr(at, length);
    t = t.substr(0, t.find('\0'));
    const size_t first = t.find_first_not_of(' '), last = t.find_last_not_of(' ');
    return first == std::string::npos ? std::string() : t.substr(first, last - first + 1);
  }

  /// Notes what checkIconImage needs of an element (0028,xxxx) directly in a sequence item.
  void noteItemAttribute(ItemSeen& item, uint16_t element, size_t at, size_t length) const {
    if (element == 0x0004 && !item.photometric) item.photometric = codeString(at, length);
    if (element >= 0x1221 && element <= 0x1223) item.segmentedLut = true;
    if (element >= 0x1101 && element <= 0x1103 && length >= 6) {
      const int i = element - 0x1101;
      const unsigned entries = u16(b_, at, big);
      item.hasDescriptor[i] = true;
      item.entries[i] = entries == 0 ? 65536u : entries;
      item.bits[i] = u16(b_, at + 4, big);
    }
    if (element >= 0x1201 && element <= 0x1203) item.lutBytes[element - 0x1201] = length;
  }

  /// GDCM's reader of an icon image asserts on a PALETTE COLOR icon whose colour tables are
  /// segmented, or not as long as their descriptors say: entries × 2 bytes for 16 bits, entries
  /// or entries × 2 for 8 (found by reading GDCM's reader after the RLE finding, each case
  /// checked with `gdcmconv --raw`).
  void checkIconImage(const ItemSeen& icon, size_t at) const {
    const auto refuse = [&](const std::string& what) {
      throw InputError(path_, "byte " + std::to_string(at), "the DICOM icon image (0088,0200) " + what);
    };
    if (!icon.photometric || photometricAsGdcmReadsIt(*icon.photometric) != "PALETTE COLOR") return;
    if (icon.segmentedLut) refuse("has segmented colour tables, which are not read");
    for (int i = 0; i < 3; ++i) {
      if (!icon.lutBytes[i]) continue;
      const uint64_t bytes = *icon.lutBytes[i], entries = icon.entries[i];
      const bool fits = icon.hasDescriptor[i] && ((icon.bits[i] == 16 && bytes == 2 * entries) ||
                                                  (icon.bits[i] == 8 && (bytes == entries || bytes == 2 * entries)));
      if (!fits)
        refuse("has a colour table (0028,120" + std::to_string(i + 1) + ") of " + std::to_string(bytes) +
               " bytes, not the size its descriptor (0028,110" + std::to_string(i + 1) + ") gives");
    }
  }

  /// Keeps the first value of a pixel attribute (0028,xxxx) of the top level.
  void noteImageAttribute(uint16_t element, size_t start, size_t at, size_t length) {
    const auto us = [&](std::optional<unsigned>& v) {
      if (!v) v = length >= 2 ? u16(b_, at, big) : 0u;
    };
    const auto text = [&](std::optional<std::string>& v) {
      if (!v) v = codeString(at, length);
    };
    switch (element) {
      case 0x0002: us(image.samples); break;
      case 0x0004:
        if (!image.photometric) image.photometricAt = start;
        text(image.photometric);
        break;
      case 0x0006: us(image.planar); break;
      case 0x0008: text(image.frames); break;
      case 0x0010: us(image.rows); break;
      case 0x0011: us(image.columns); break;
      case 0x0100: us(image.bitsAllocated); break;
      case 0x0101:
        if (!image.bitsStored) image.bitsStoredAt = start;
        us(image.bitsStored);
        break;
      default: break;
    }
  }

  /// The numbers of a decimal-string value (DS: backslash-separated, spaces around), or nothing
  /// where one of them is not a finite number; none for a blank value.
  std::optional<std::vector<double>> decimals(size_t at, size_t length) const {
    std::string text = b_.substr(at, length);
    text = text.substr(0, text.find('\0'));
    std::vector<double> values;
    if (text.find_first_not_of(' ') == std::string::npos) return values;
    for (size_t from = 0; from <= text.size();) {  // each value between backslashes, the last too
      const size_t to = std::min(text.find('\\', from), text.size());
      const std::string part = text.substr(from, to - from);
      from = to + 1;
      const size_t first = part.find_first_not_of(' '), last = part.find_last_not_of(' ');
      if (first == std::string::npos) return std::nullopt;
      const std::string number = part.substr(first, last - first + 1);
      // from_chars: the C locale's decimal point, whatever locale the host process has set.
      const char* begin = number.c_str() + (number[0] == '+' ? 1 : 0);
      double v = 0;
      const auto [end, error] = std::from_chars(begin, number.c_str() + number.size(), v);
      if (error != std::errc() || end != number.c_str() + number.size() || !std::isfinite(v)) return std::nullopt;
      values.push_back(v);
    }
    return values;
  }

  /// Where GDCM replaces the geometry or the rescale of the image by a default because the value
  /// it reads is unusable, the volume would be misplaced, misproportioned or misscaled without a
  /// word (found by hand, each loaded by `kinvis info` before): a Pixel Spacing (0028,0030) with a
  /// value that is not a positive number (0\0, -1\-1, ab\cd became 1 by 1); an Image Orientation
  /// (0020,0037) that is not two orthogonal directions once GDCM normalises it (all zeros, NaN,
  /// five numbers became the identity); an Image Position (0020,0032) that is not three numbers
  /// (became 0); a Rescale Slope (0028,1053) that is not one non-zero number or an Intercept
  /// (0028,1052) that is not one number (became 1 and 0). A blank value is GDCM's to default, and
  /// a Pixel Spacing of one value (GDCM takes it for both axes) or three (the first two) is read.
  void checkGeometryValue(uint16_t group, uint16_t element, size_t start, size_t at, size_t length) const {
    const std::optional<std::vector<double>> v = decimals(at, length);
    if (v && v->empty()) return;
    const std::string text = codeString(at, length);
    const auto refuse = [&](const char* name, const char* expected) {
      throw InputError(path_, "byte " + std::to_string(start),
                       std::string("DICOM ") + name + " " + tagName(group, element) + " is '" + text + "': expected " + expected);
    };
    const auto positive = [&] { return std::all_of(v->begin(), v->end(), [](double x) { return x > 0; }); };
    if (group == 0x0028 && element == 0x0030) {
      if (!v || !positive()) refuse("Pixel Spacing", "positive numbers (row\\column spacing)");
    } else if (group == 0x0020 && element == 0x0037) {
      bool valid = v && v->size() == 6;
      if (valid) {
        gdcm::DirectionCosines cosines(v->data());
        if (!cosines.IsValid()) cosines.Normalize();
        valid = cosines.IsValid();
      }
      if (!valid) refuse("Image Orientation (Patient)", "two orthogonal directions, six numbers");
    } else if (group == 0x0020 && element == 0x0032) {
      if (!v || v->size() != 3) refuse("Image Position (Patient)", "three numbers");
    } else if (group == 0x0028 && element == 0x1053) {
      if (!v || v->size() != 1 || (*v)[0] == 0) refuse("Rescale Slope", "one number other than 0");
    } else if (group == 0x0028 && element == 0x1052) {
      if (!v || v->size() != 1) refuse("Rescale Intercept", "one number");
    }
  }

  /// The elements of one item, up to `end` (a defined length) or its item delimiter.
  size_t dataSet(size_t pos, size_t end, bool undefined, bool explicitVr, int depth) {
    while (undefined || pos < end) {
      if (end - pos < 8)
        throw InputError(path_, "byte " + std::to_string(pos),
                         undefined ? "the file ends inside a DICOM sequence item: expected its delimiter (FFFE,E00D)"
                                   : "a DICOM element header runs past the end of its item (byte " +
                                         std::to_string(end) + ")");
      const uint16_t group = u16(b_, pos, big), element = u16(b_, pos + 2, big);
      if (group == kItemGroup) {
        if (undefined && element == kItemEnd) return delimiterEnd("", pos);
        throw InputError(path_, "byte " + std::to_string(pos),
                         "DICOM " + tagName(group, element) + " inside a sequence item, where an element belongs");
      }
      std::string vr;
      uint64_t length = 0;
      size_t header = 8;
      if (explicitVr) {
        vr = b_.substr(pos + 4, 2);
        if (!isKnownVr(vr))
          throw InputError(path_, "byte " + std::to_string(pos),
                           "DICOM element " + tagName(group, element) + " in a sequence item has no VR DICOM defines");
        if (longVr(vr)) {
          if (end - pos < 12)
            throw InputError(path_, "byte " + std::to_string(pos),
                             "a DICOM element header runs past the end of its item or the file");
          length = u32(b_, pos + 8, big), header = 12;
        } else {
          length = u16(b_, pos + 6, big);
        }
      } else {
        length = u32(b_, pos + 4, big);
      }
      pos = value(group, element, vr, length, pos, pos + header, end, explicitVr, depth);
    }
    return pos;
  }

  /// The end of the delimiter at `pos`, whose length must be 0 (PS3.5 7.5; fuzz_volume_dicom:
  /// GDCM allocated the 2.4 GB a sequence delimiter of encapsulated pixel data declared).
  size_t delimiterEnd(const std::string& tag, size_t pos) const {
    const uint32_t length = u32(b_, pos + 4, big);
    if (length != 0)
      throw InputError(path_, "byte " + std::to_string(pos),
                       std::string("a DICOM ") + (tag.empty() ? "item" : "sequence") + " delimiter" +
                           (tag.empty() ? "" : " of " + tag) + " declares " + std::to_string(length) +
                           " bytes: expected 0");
    return pos + 8;
  }

  /// The 8 bytes of an item or delimiter tag and length at `pos`, which must be in group FFFE.
  std::pair<uint16_t, uint16_t> itemHeader(const std::string& tag, size_t pos, size_t end, const char* in) const {
    if (end - pos < 8)
      throw InputError(path_, "byte " + std::to_string(pos),
                       std::string("the DICOM ") + in + " " + tag + " ends before its " +
                           (end == b_.size() ? "delimiter (FFFE,E0DD): the file ends" : "declared length"));
    const uint16_t group = u16(b_, pos, big), element = u16(b_, pos + 2, big);
    if (group != kItemGroup)
      throw InputError(path_, "byte " + std::to_string(pos),
                       std::string("expected an item or delimiter (FFFE,...) in the ") + in + " " + tag + ", found " +
                           tagName(group, element));
    return {group, element};
  }

  const std::string& path_;
  const std::string& b_;
  std::vector<ItemSeen> items_;  // the items being walked, innermost last
  std::vector<uint32_t> geometrySeen_;  // the geometry and rescale tags checked (checkGeometryValue)
};

/// Photometric Interpretation (0028,0004) as GDCM reads it (PhotometricInterpretation::GetPIType):
/// cut at a NUL, spaces trimmed, then the first of its names that the text begins, so "MONO" is
/// MONOCHROME1 and "P" PALETTE COLOR. Empty when it names none, which GDCM replaces by the
/// default for the samples per pixel (unless the value is blank: then it reads before the string).
std::string photometricAsGdcmReadsIt(const std::string& text) {
  static const char* const kNames[] = {"MONOCHROME1",     "MONOCHROME2",     "PALETTE COLOR", "RGB",     "HSV",
                                       "ARGB",            "CMYK",            "YBR_FULL",      "YBR_FULL_422",
                                       "YBR_PARTIAL_422", "YBR_PARTIAL_420", "YBR_ICT",       "YBR_RCT"};
  for (const char* name : kNames)
    if (std::string(name).compare(0, text.size(), text) == 0) return name;
  return "";
}

/// The samples per pixel GDCM takes for an image: those its Photometric Interpretation implies
/// when it names one (GDCM overrides Samples per Pixel with them), else the given, default 1.
unsigned samplesAsGdcmReadsThem(const std::string& photometric, std::optional<unsigned> given) {
  if (photometric.rfind("MONOCHROME", 0) == 0) return 1;
  if (photometric == "ARGB" || photometric == "CMYK") return 4;
  if (!photometric.empty()) return 3;
  return given.value_or(1);
}

using Fragments = std::vector<std::pair<size_t, size_t>>;

/// RLE Lossless pixel data (PS3.5 annex G) against the image it must decode to: GDCM's decoder
/// trusts both and asserts (abort, the release program too) on a segment that decodes to more or
/// fewer bytes than Rows times Columns, a segment count it divides by, a first segment not at byte
/// 64, Bits Allocated other than 8, 16 or 32 (fuzz_volume_dicom: a damaged RLE slice with Bits
/// Allocated 48, tests/io/regressions/dicom_rle_*). Each frame is one fragment after the Basic
/// Offset Table (PS3.5 A.4.2) and is decoded here, without output: the segments are read as GDCM
/// reads them, from their offset, within their fragment.
void checkRleFrames(const std::string& path, const std::string& b, const NestedWalk::PixelModule& image,
                    const Fragments& fragments, const std::string& photometric) {
  const auto refuseRle = [&](size_t where, const std::string& what) {
    throw InputError(path, "byte " + std::to_string(where), "RLE pixel data: " + what);
  };
  const size_t at = fragments.front().first;
  if (image.rows.value_or(0) == 0 || image.columns.value_or(0) == 0)
    refuseRle(at, "expected Rows (0028,0010) and Columns (0028,0011) above 0");
  const unsigned bits = image.bitsAllocated.value_or(0);
  if (bits != 8 && bits != 16 && bits != 32)
    refuseRle(at, "Bits Allocated (0028,0100) is " + (image.bitsAllocated ? std::to_string(bits) : "missing") +
                      ": expected 8, 16 or 32");
  const unsigned samples = samplesAsGdcmReadsThem(photometric, image.samples);
  if (samples != 1 && samples != 3)
    refuseRle(at, std::to_string(samples) + " samples per pixel: expected 1 or 3");
  if (image.planar.value_or(0) > 1)
    refuseRle(at, "Planar Configuration (0028,0006) is " + std::to_string(*image.planar) + ": expected 0 or 1");
  // GDCM's decoder stops (and asserts) on the interpretations it has no conversion for.
  for (const char* unhandled : {"HSV", "CMYK", "YBR_PARTIAL_422", "YBR_PARTIAL_420"})
    if (photometric == unhandled) refuseRle(at, "Photometric Interpretation " + photometric + " is not decoded");
  uint64_t frames = 1;
  if (image.frames && !image.frames->empty()) {
    const std::string& f = *image.frames;
    if (f.size() > 9 || f.find_first_not_of("0123456789") != std::string::npos || std::stoul(f) == 0)
      refuseRle(at, "Number of Frames (0028,0008) is '" + f + "': expected a whole number above 0");
    frames = std::stoul(f);
  }
  if (fragments.size() - 1 != frames)
    refuseRle(at, std::to_string(fragments.size() - 1) + " fragments after the Basic Offset Table for " +
                   std::to_string(frames) + (frames == 1 ? " frame" : " frames") + ": expected one per frame");
  const uint64_t segmentBytes = uint64_t(*image.rows) * *image.columns;
  const unsigned segments = bits / 8 * samples;
  for (size_t k = 1; k < fragments.size(); ++k) {
    const auto [start, length] = fragments[k];
    const std::string frame = "frame " + std::to_string(k);
    if (length < 64) refuseRle(start, frame + " is " + std::to_string(length) + " bytes, shorter than its 64-byte header");
    const uint32_t count = u32(b, start);
    if (count != segments)
      refuseRle(start, frame + " has " + std::to_string(count) + " segments: expected " + std::to_string(segments) +
                        " for " + std::to_string(bits) + " bits and " + std::to_string(samples) +
                        (samples == 1 ? " sample" : " samples") + " per pixel");
    uint32_t previous = 0;
    for (unsigned i = 0; i < count; ++i) {
      const uint32_t offset = u32(b, start + 4 + 4 * i);
      if ((i == 0 && offset != 64) || (i > 0 && offset <= previous) || offset >= length)
        refuseRle(start + 4 + 4 * i, frame + ": segment " + std::to_string(i + 1) + " starts at byte " +
                                      std::to_string(offset) + (i == 0 ? ": expected 64" : ", out of order or past the fragment's " + std::to_string(length) + " bytes"));
      previous = offset;
    }
    for (unsigned i = 0; i < count; ++i) {
      size_t p = start + u32(b, start + 4 + 4 * i);
      const size_t end = start + length;
      uint64_t out = 0;
      const auto where = [&] { return frame + ", segment " + std::to_string(i + 1) + ": "; };
      while (out < segmentBytes) {
        if (p >= end)
          refuseRle(p, where() + "ends after " + std::to_string(out) + " of its " + std::to_string(segmentBytes) + " bytes");
        const int run = int8_t(b[p++]);
        if (run == -128) continue;  // a no-op
        const size_t in = run >= 0 ? size_t(run) + 1 : 1;
        if (end - p < in) refuseRle(p, where() + "a run goes past the end of the fragment");
        p += in;
        out += run >= 0 ? uint64_t(run) + 1 : uint64_t(1 - run);
      }
      if (out != segmentBytes)
        refuseRle(p, where() + "decodes to " + std::to_string(out) + " bytes: expected " + std::to_string(segmentBytes) +
                      " (Rows times Columns)");
    }
  }
}

/// The lossless and lossy JPEG, JPEG-LS and JPEG 2000 transfer syntaxes (PS3.5 A.4.1, A.4.3, A.4.4).
bool isJpegFamily(const std::string& syntax) {
  static const char* const kSyntaxes[] = {"1.2.840.10008.1.2.4.50", "1.2.840.10008.1.2.4.51", "1.2.840.10008.1.2.4.57",
                                         "1.2.840.10008.1.2.4.70", "1.2.840.10008.1.2.4.80", "1.2.840.10008.1.2.4.81",
                                         "1.2.840.10008.1.2.4.90", "1.2.840.10008.1.2.4.91", "1.2.840.10008.1.2.4.92",
                                         "1.2.840.10008.1.2.4.93"};
  return std::find(std::begin(kSyntaxes), std::end(kSyntaxes), syntax) != std::end(kSyntaxes);
}

/// The frame header of each JPEG, JPEG-LS or JPEG 2000 codestream that starts a fragment, against
/// the image: GDCM's decoders make the picture the codestream describes and GDCM then asserts
/// that it holds the image the data set describes (Bitmap::TryJPEGLSCodec, `len <=
/// outbv->GetLength()`; found by hand: a grey JPEG-LS slice whose Photometric Interpretation was
/// made RGB). Columns, rows, components and sample size must agree; what is inside the
/// entropy-coded data is left to the decoders, which report damage as an error.
void checkCodestreams(const std::string& path, const std::string& b, const NestedWalk::PixelModule& image,
                      const Fragments& fragments, unsigned samples) {
  const auto be16 = [&](size_t at) { return unsigned(uint8_t(b[at])) << 8 | uint8_t(b[at + 1]); };
  const auto be32 = [&](size_t at) { return uint32_t(be16(at)) << 16 | be16(at + 2); };
  const unsigned bits = image.bitsAllocated.value_or(0);
  for (size_t k = 1; k < fragments.size(); ++k) {
    const auto [start, length] = fragments[k];
    const size_t end = start + length;
    const auto refuse = [&](size_t at, const std::string& what) {
      throw InputError(path, "byte " + std::to_string(at), "compressed pixel data, fragment " + std::to_string(k) + ": " + what);
    };
    uint64_t columns = 0, rows = 0;
    unsigned components = 0, precision = 0;
    bool jpeg = false;  // a JPEG codestream for libjpeg (not JPEG-LS, not JPEG 2000)
    if (length >= 4 && be16(start) == 0xFF4F && be16(start + 2) == 0xFF51) {
      // JPEG 2000 codestream: SOC, then SIZ (ISO 15444-1 A.5.1).
      const size_t siz = start + 4;
      if (end - siz < 40) refuse(siz, "the JPEG 2000 image size (SIZ) is cut");
      const size_t sizLength = be16(siz);
      components = be16(siz + 36);
      if (sizLength != 38 + 3 * size_t(components) || end - siz < sizLength)
        refuse(siz, "the JPEG 2000 image size (SIZ) does not hold its " + std::to_string(components) + " components");
      const uint32_t x = be32(siz + 4), y = be32(siz + 8), x0 = be32(siz + 12), y0 = be32(siz + 16);
      if (x0 >= x || y0 >= y) refuse(siz, "the JPEG 2000 image has no area");
      columns = x - x0, rows = y - y0;
      precision = (uint8_t(b[siz + 38]) & 0x7F) + 1u;
      for (unsigned c = 1; c < components; ++c)
        if ((uint8_t(b[siz + 38 + 3 * c]) & 0x7F) + 1u != precision)
          refuse(siz, "the JPEG 2000 components differ in precision");
    } else if (length >= 2 && be16(start) == 0xFFD8) {
      // JPEG or JPEG-LS: the markers after SOI up to the first scan (SOS), as jpeg_read_header
      // reads them. GDCM asserts on any warning libjpeg gives there (fuzz_volume_dicom: two stray
      // bytes before a marker, tests/io/regressions/dicom_jpeg_extraneous_bytes_gdcm_assert/):
      // bytes between segments, a JFIF version other than 1, an Adobe transform it does not know
      // for the components, a stream that ends before its scan.
      size_t at = start + 2, adobeAt = 0;
      bool frame = false;
      int adobeTransform = -1;
      while (true) {
        if (end - at < 4 || uint8_t(b[at]) != 0xFF)
          refuse(at, "expected a JPEG marker where the segment before it ends");
        const unsigned marker = uint8_t(b[at + 1]);
        if (marker == 0xFF) { ++at; continue; }  // fill bytes
        if (marker == 0x00) refuse(at, "expected a JPEG marker where the segment before it ends");
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) { at += 2; continue; }
        if (marker == 0xD8 || marker == 0xD9) refuse(at, "the JPEG codestream ends before its scan");
        const size_t segment = be16(at + 2);
        if (segment < 2 || end - at - 2 < segment) refuse(at, "a JPEG marker segment runs past its fragment");
        const size_t data = at + 4, dataLength = segment - 2;
        if (marker == 0xDA) {
          if (!frame) refuse(at, "the JPEG codestream has no frame header before its scan");
          // libjpeg names the colours of 3 and 4 components by the Adobe transform, and warns
          // about one it does not know.
          if ((components == 3 && adobeTransform > 1) || (components == 4 && adobeTransform >= 0 &&
                                                          adobeTransform != 0 && adobeTransform != 2))
            refuse(adobeAt, "Adobe colour transform " + std::to_string(adobeTransform) + " for " +
                                std::to_string(components) + " components");
          break;
        }
        const bool frameHeader = (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) ||
                                 marker == 0xF7;
        if (frameHeader && !frame) {
          if (segment < 8) refuse(at, "the JPEG frame header is cut");
          precision = uint8_t(b[at + 4]);
          rows = be16(at + 5), columns = be16(at + 7);
          components = uint8_t(b[at + 9]);
          if (segment < 8 + 3 * size_t(components)) refuse(at, "the JPEG frame header does not hold its components");
          frame = true;
          jpeg = marker != 0xF7;
        }
        if (marker == 0xE0 && dataLength >= 14 && b.compare(data, 5, std::string("JFIF\0", 5)) == 0 &&
            uint8_t(b[data + 5]) != 1)
          refuse(at, "JFIF version " + std::to_string(uint8_t(b[data + 5])) + ": expected 1");
        if (marker == 0xEE && dataLength >= 12 && b.compare(data, 5, "Adobe") == 0 && adobeTransform < 0)
          adobeTransform = uint8_t(b[data + 11]), adobeAt = at;
        at += 2 + segment;
      }
    } else {
      continue;  // a fragment continuing a frame, or no codestream GDCM recognises: left to it
    }
    if (columns != image.columns.value_or(0) || rows != image.rows.value_or(0))
      refuse(start, "the codestream is " + std::to_string(columns) + " by " + std::to_string(rows) +
                        " pixels, the image (0028,0011) by (0028,0010) " + std::to_string(image.columns.value_or(0)) +
                        " by " + std::to_string(image.rows.value_or(0)));
    if (components != samples)
      refuse(start, "the codestream has " + std::to_string(components) + " components, the image " +
                        std::to_string(samples) + " samples per pixel");
    if (precision == 0 || precision > 16 || (precision <= 8) != (bits == 8) || (bits != 8 && bits != 16))
      refuse(start, "the codestream's samples are " + std::to_string(precision) + " bits, in " + std::to_string(bits) +
                        " allocated (0028,0100): expected up to 8 in 8 or 9 to 16 in 16");
    // GDCM's JPEG decoders assert on a lossless codestream of fewer bits than Bits Stored (found
    // by hand: 9 to 12 bits with 16 stored; GDCM takes Bits Stored above Bits Allocated as these).
    const unsigned stored = std::min(image.bitsStored.value_or(0), bits);
    if (jpeg && precision < stored)
      refuse(start, "the codestream's samples are " + std::to_string(precision) + " bits, fewer than the " +
                        std::to_string(stored) + " stored (0028,0101)");
  }
}

/// GDCM reads a file as ACR-NEMA where its file meta group is empty and no SOP Class UID
/// (0008,0016) has a value, and then asserts unless a Recognition Code (0008,0010) with a value
/// is, byte for byte, ACR-NEMA 2.0 or 1.0, or reads as ACRNEMA_LIBIDO_1.1 or 1.0 up to a NUL
/// (fuzz_volume_dicom: "ACRNEMA", tests/io/regressions/dicom_acr_nema_recognition_code_gdcm_assert/).
void checkAcrNemaRecognitionCode(const std::string& path, const NestedWalk& walk, bool metaGroup) {
  if (metaGroup || walk.sopClass || !walk.recognitionCode) return;
  const std::string& code = *walk.recognitionCode;
  const std::string upToNul = code.substr(0, code.find('\0'));
  if (code == "ACR-NEMA 2.0" || code == "ACR-NEMA 1.0" || upToNul == "ACRNEMA_LIBIDO_1.1" || upToNul == "ACRNEMA_LIBIDO_1.0")
    return;
  throw InputError(path, "byte " + std::to_string(walk.recognitionCodeAt),
                   "DICOM Recognition Code (0008,0010) of a file without a file meta group or SOP Class UID is '" +
                       upToNul + "': expected ACR-NEMA 2.0 or ACR-NEMA 1.0");
}

/// The image's pixel attributes, checked where GDCM's image reader and decoders trust them and
/// assert (abort, the release program too). For every transfer syntax: a Photometric
/// Interpretation that is blank (GDCM reads before its string) or PALETTE COLOR (found by hand
/// after the RLE finding: without its three lookup tables GDCM asserts; with them the samples are
/// indices into a colour table, not a scalar field kinvis can show); YBR_PARTIAL_422,
/// YBR_PARTIAL_420 and YBR_ICT on pixel data that is not compressed; fewer Bits Stored than Bits
/// Allocated, unless 16 are allocated. Then RLE frames
/// (checkRleFrames) and JPEG-family codestream headers (checkCodestreams).
void checkImagePixels(const std::string& path, const std::string& b, const NestedWalk& walk,
                      const std::string& syntax) {
  const auto& image = walk.image;
  const auto& fragments = walk.pixelFragments;
  const auto refuse = [&](size_t at, const std::string& what) {
    throw InputError(path, "byte " + std::to_string(at), what);
  };
  // A value of no bytes is no value to GDCM, which then takes the default.
  std::string photometric;
  if (image.photometric) {
    if (image.photometric->empty()) refuse(image.photometricAt, "DICOM Photometric Interpretation (0028,0004) is blank");
    photometric = photometricAsGdcmReadsIt(*image.photometric);
    if (photometric == "PALETTE COLOR")
      refuse(image.photometricAt,
             "DICOM Photometric Interpretation (0028,0004) is PALETTE COLOR: an image of colour-table indices, not "
             "the scalar samples kinvis shows");
  }
  // GDCM keeps fewer stored bits than allocated only in 16: with 8, 12, 24 or 32 allocated it
  // asserts (ImageCodec::DecodeByStreams, DoOverlayCleanup; found by hand after the RLE finding).
  const unsigned allocated = image.bitsAllocated.value_or(0), stored = image.bitsStored.value_or(0);
  if (stored > 0 && stored < allocated && allocated != 16)
    refuse(image.bitsStoredAt, "DICOM Bits Stored (0028,0101) is " + std::to_string(stored) + " of " + std::to_string(allocated) +
                  " allocated (0028,0100): fewer stored than allocated bits are read only in 16");
  // GDCM's decoder of native pixel data asserts on the interpretations only lossy compression
  // produces (found by hand with PALETTE COLOR).
  if (fragments.empty())
    for (const char* compressedOnly : {"YBR_PARTIAL_422", "YBR_PARTIAL_420", "YBR_ICT"})
      if (photometric == compressedOnly)
        refuse(image.photometricAt, "DICOM Photometric Interpretation (0028,0004) is " + photometric +
                                        ", which only compressed pixel data may have; these pixels are not compressed");
  if (fragments.empty()) return;
  if (syntax == kRleLossless) checkRleFrames(path, b, image, fragments, photometric);
  if (isJpegFamily(syntax)) checkCodestreams(path, b, image, fragments, samplesAsGdcmReadsThem(photometric, image.samples));
}

/// How GDCM reads a file without the Part 10 preamble, from its first element (fuzz_volume_dicom:
/// a file starting with (0010,0000) and VR OD, which GDCM reads as explicit VR, was not walked and
/// GDCM asserted on it).
enum class Start { MetaGroup, ExplicitDataSet, ExplicitBigEndianDataSet, ImplicitDataSet, NotFollowed };

Start startWithoutPreamble(const std::string& path, const std::string& b, size_t at = 0) {
  if (b.size() < at + 4) return Start::NotFollowed;  // GDCM cannot read a tag: not DICOM to it
  const uint16_t group = u16(b, at), element = u16(b, at + 2);
  const std::string vr = b.substr(at + 4, std::min<size_t>(2, b.size() - at - 4));
  if (group == 0x0002) return Start::MetaGroup;
  // GDCM takes "??" (its name for an invalid VR) for a VR too, and reads the file as explicit VR
  // with an element it cannot decode (fuzz_volume_dicom: a 1 GB allocation).
  if (vr == "??" && (group == 0x0008 || group == 0x0800 || element != 0x0010))
    throw InputError(path, "byte " + std::to_string(at),
                     "DICOM element " + tagName(group, element) + " with VR '?\?', which DICOM does not define");
  if (group == 0x0008) return isKnownVr(vr) ? Start::ExplicitDataSet : Start::ImplicitDataSet;
  // (0008,...) in big endian: explicit VR (GDCM refuses implicit VR big endian).
  if (group == 0x0800) return isKnownVr(vr) ? Start::ExplicitBigEndianDataSet : Start::NotFollowed;
  if (element == 0x0010) return Start::ImplicitDataSet;  // a private creator, to GDCM
  // Any other first element with a VR: explicit, little endian where group and element are
  // below 0x100, big endian otherwise (fuzz_volume_dicom: (D200,0000) read as (00D2,0000) with
  // a 990 MB length, which GDCM allocated).
  if (isKnownVr(vr))
    return group > 0xFF || element > 0xFF ? Start::ExplicitBigEndianDataSet : Start::ExplicitDataSet;
  // A group length (0000,0000) of 4 bytes in implicit VR: GDCM decides again from the next
  // element and asserts unless that one is implicit too.
  if (group == 0 && element == 0 && b.size() >= at + 12 && u32(b, at + 4) == 4) {
    if (startWithoutPreamble(path, b, at + 12) == Start::ImplicitDataSet) return Start::ImplicitDataSet;
    throw InputError(path, "byte " + std::to_string(at + 12),
                     "a DICOM file without a preamble starts with an implicit VR group length, and its next element "
                     "is not implicit VR");
  }
  return Start::NotFollowed;  // GDCM finds no DICOM encoding in it and refuses it
}

constexpr const char* kDeflated = "1.2.840.10008.1.2.1.99";

/// The raw deflate stream `compressed` inflated, at most `limit` bytes; nullopt where zlib finds
/// it damaged or cut, or it inflates to more.
std::optional<std::string> inflateRaw(const std::string& compressed, size_t limit) {
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return std::nullopt;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  z.avail_in = uInt(compressed.size());
  std::string out;
  char chunk[16384];
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof chunk;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(chunk, sizeof chunk - z.avail_out);
    if (out.size() > limit || (rc == Z_BUF_ERROR && z.avail_in == 0)) break;
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END || out.size() > limit) return std::nullopt;
  return out;
}

/// The walk of the file's bytes `b`; `inflated` when the data set after the meta group is a
/// deflated one already inflated (its syntax is then read as explicit VR little endian).
void checkDicomBytes(const std::string& path, const std::string& b, bool inflated);

}  // namespace

void checkDicomLengths(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  checkDicomBytes(path, ss.str(), false);
}

namespace {

void checkDicomBytes(const std::string& path, const std::string& b, bool inflated) {
  NestedWalk nested(path, b);
  size_t pos = 0;
  bool explicitVr = true;  // the meta group is explicit; the data set's syntax decides after
  bool metaDone = false;
  // Whether the data set is explicit VR by its transfer syntax (or, without a meta group, by
  // its first element), not by default.
  bool explicitSyntax = false;
  const bool preamble = b.size() >= 132 && b.compare(128, 4, "DICM") == 0;
  if (preamble) pos = 132;
  // After the preamble GDCM expects the meta group; without it, it decides as for a file
  // without the preamble, from the element after "DICM".
  if (!preamble || (b.size() >= 136 && u16(b, 132) != 0x0002)) {
    switch (startWithoutPreamble(path, b, pos)) {
      case Start::MetaGroup: break;
      case Start::ExplicitDataSet: metaDone = true, explicitSyntax = true; break;
      case Start::ExplicitBigEndianDataSet: metaDone = true, explicitSyntax = true, nested.big = true; break;
      case Start::ImplicitDataSet: metaDone = true, explicitVr = false; break;
      case Start::NotFollowed: return;
    }
  }
  // The transfer syntax as first given: GDCM keeps the first of two elements with one tag
  // (fuzz_volume_dicom: a second (0002,0010) made the walk miss the RLE syntax GDCM decoded, and
  // GDCM's RLE decoder crashed on the frame the walk had not checked).
  std::string syntax;
  bool syntaxSeen = false;
  bool seenMeta = false;
  while (true) {
    // GDCM asserts (abort, in the release program too) where the stream ends inside an element's
    // header, and where it ends in the file meta group, right after its last element included: it
    // reads one tag past the group (fuzz_volume_mhd: DICM at byte 128 and 2 bytes). A data set
    // may end with up to 3 stray bytes: GDCM stops at a tag it cannot read.
    const size_t left = b.size() - pos;
    if (left < 4) {
      if (metaDone) {
        checkAcrNemaRecognitionCode(path, nested, seenMeta);
        checkImagePixels(path, b, nested, syntax);
        return;
      }
      throw InputError(path, "byte " + std::to_string(b.size()),
                       "the file ends in its DICOM file meta group: expected the data set after it");
    }
    // The meta group is group 0002, little endian; a command group (0000) may come before it,
    // not after (fuzz_volume_dicom: group 0000 elements after the meta group stopped the walk,
    // and a 1.2 GB length after them, in the implicit VR data set, went unseen: GDCM allocated
    // it).
    if (!metaDone) {
      const uint16_t metaGroup = u16(b, pos);
      if (metaGroup == 0x0002) seenMeta = true;
      if (metaGroup > 0x0002 || (metaGroup < 0x0002 && seenMeta)) {
        metaDone = true;
        // The transfer syntax as GDCM reads it, a C string (fuzz_volume_dicom: "1.2.840.10008.1.2",
        // a NUL and 1,000 bytes more was implicit VR to GDCM, which allocated a 3.7 GB length,
        // and unknown to the walk, which stopped). Implicit VR little endian is 1.2.840.10008.1.2
        // exactly, explicit VR big endian ...1.2.2, deflate ...1.2.1.99 (not walked); every other
        // syntax (explicit VR little endian, compressed pixels) has an explicit VR little endian
        // data set.
        syntax = syntax.substr(0, syntax.find('\0'));
        while (!syntax.empty() && syntax.back() == ' ') syntax.pop_back();
        if (syntax == "1.2.840.10008.1.2") explicitVr = false;
        else if (syntax == "1.2.840.10008.1.2.2") explicitVr = explicitSyntax = true, nested.big = true;
        else if (syntax == kDeflated && !inflated) {
          // GDCM inflates the data set and reads it as explicit VR little endian (fuzz_volume_dicom:
          // a damaged deflated data set made it allocate 1.9 GB): so does the walk, then walks it.
          const auto data = inflateRaw(b.substr(pos), size_t(1) << 30);
          if (!data)
            throw InputError(path, "byte " + std::to_string(pos),
                             "the deflated DICOM data set does not inflate (damaged, cut, or over 1 GiB)");
          return checkDicomBytes(path, b.substr(0, pos) + *data, true);
        } else if (!syntax.empty()) {
          explicitVr = explicitSyntax = true;  // after an implicit meta group too
        }
      }
    }
    const bool big = nested.big;
    const uint16_t group = u16(b, pos, big), element = u16(b, pos + 2, big);
    // Items and delimiters belong in sequences (fuzz_volume_dicom: GDCM asserted on (FFFE,9C00)
    // as a data set's first element).
    if (group == kItemGroup)
      throw InputError(path, "byte " + std::to_string(pos),
                       "DICOM " + tagName(group, element) + " outside a sequence, where an element belongs");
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
    // An element without a VR in an explicit VR data set makes GDCM read the file again in other
    // encodings, guessing (fuzz_volume_dicom: 16-bit lengths for every VR, and an 808 MB
    // allocation).
    if (metaDone && explicitSyntax && !isKnownVr(vr))
      throw InputError(path, "byte " + std::to_string(pos),
                       "DICOM element " + tagName(group, element) +
                           " of an explicit VR data set has no VR DICOM defines");
    if (explicitVr && !isVr(vr)) {
      // Not explicit after all: GDCM then reads the element as implicit VR (its "compat" mode,
      // fuzz_volume_dicom: a 4 GB meta-group length), so that length must fit too, and so must
      // those of the implicit elements after it (fuzz_volume_dicom: a meta group with no transfer
      // syntax, group 0000 elements without a VR, then a 1.1 GB length GDCM allocated).
      const uint32_t length = u32(b, pos + 4, big);
      if (length == kUndefinedLength || pos + 8 + uint64_t(length) > b.size())
        throw InputError(path, "byte " + std::to_string(pos),
                         "DICOM element without a VR declares " + std::to_string(length) +
                             " bytes, past the end of the file (" + std::to_string(b.size()) + " bytes)");
      // A meta group whose first element has no VR is implicit VR throughout, to GDCM: it goes
      // on to the group's end (fuzz_volume_dicom: an 8-byte implicit meta element and nothing
      // after it made GDCM assert).
      explicitVr = false;
      if (group == 0x0002 && !metaDone) {
        if (element == 0x0010 && !syntaxSeen) syntax = b.substr(pos + 8, size_t(length)), syntaxSeen = true;
      } else {
        metaDone = true;
      }
      pos += 8 + size_t(length);
      continue;
    }
    const uint64_t length = !explicitVr       ? u32(b, pos + 4, big)
                            : headerBytes == 12 ? u32(b, pos + 8, big)
                                                : u16(b, pos + 6, big);
    // GDCM reads the meta group flat and asserts on a sequence or an undefined length in it.
    if (!metaDone && group == 0x0002 && ((explicitVr && vr == "SQ") || length == kUndefinedLength))
      throw InputError(path, "byte " + std::to_string(pos),
                       "DICOM file meta element " + tagName(group, element) +
                           (length != kUndefinedLength ? " is a sequence" : " has an undefined length"));
    const size_t next = nested.value(group, element, explicitVr ? vr : "", length, pos, pos + headerBytes,
                                     b.size(), explicitVr, 0);
    if (!metaDone && group == 0x0002 && element == 0x0010 && length != kUndefinedLength && !syntaxSeen)
      syntax = b.substr(pos + headerBytes, size_t(length)), syntaxSeen = true;
    pos = next;
  }
}

}  // namespace

void checkDicomDirectory(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file(ec)) checkDicomLengths(e.path().string());
}

}  // namespace kinvis
