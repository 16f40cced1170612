// Header parsers for the checks before ITK (volume_header.hpp): just enough of each format to find
// the dimension count, sizes, spacing, origin and direction, and where the samples are stored.
#include "kinvis/io/volume/volume_header.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>

#include "kinvis/core/error.hpp"
#include "kinvis/io/quoted_text.hpp"
#include "kinvis/io/volume/volume_file_text.hpp"
#include "kinvis/io/volume/volume_preflight.hpp"

namespace kinvis {
namespace {

using namespace volume_file;


/// A header value and the 1-based line it is on.
struct Field {
  std::string value;
  int line = 0;
};

/// White space as MetaIO skips it (isspace in the C locale).
constexpr const char* kSpace = " \t\r\n\v\f";

std::string trim(std::string s) {
  const char* ws = " \t\r";
  s.erase(0, s.find_first_not_of(ws));
  const size_t e = s.find_last_not_of(ws);
  return e == std::string::npos ? "" : s.substr(0, e + 1);
}

/// A parsed header's value for `key`, trimmed; "" when the key is absent.
std::string trimmedValue(const std::map<std::string, Field>& fields, const std::string& key) {
  const auto it = fields.find(key);
  return it == fields.end() ? std::string() : trim(it->second.value);
}

std::string at(int line) {
  return "line " + std::to_string(line);
}

/// The numbers of a field's value; `(),` count as spaces (NRRD vectors). Throws for a word that is
/// not a number (strtod reads nan and inf, which the geometry check then refuses).
std::vector<double> numbers(const std::string& path, const std::string& key, const Field& f) {
  std::string text = f.value;
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == '(' || c == ')' || c == ','; }, ' ');
  std::istringstream in(text);
  std::vector<double> out;
  for (std::string word; in >> word;) {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0')
      throw InputError(path, at(f.line), key + ": expected numbers, got '" + trim(f.value) + "'");
    out.push_back(v);
  }
  return out;
}

/// Checks one part of the geometry at the line it came from.
void checkAt(const std::string& path, int line, VolumeGeometry g, const VolumeLimits& limits) {
  checkVolumeGeometry(path, at(line), g, limits);
}

/// A dimension count from the header text: refused unless a small whole number.
int dimensionCount(const std::string& path, const std::string& key, const Field& f) {
  char* end = nullptr;
  const std::string v = trim(f.value);
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0' || !(d >= 1 && d <= 16) || d != std::floor(d))
    throw InputError(path, at(f.line), key + " = '" + v + "': expected 3 (a 3-D volume)");
  return int(d);
}

void checkSizes(const std::string& path, const Field& f, const std::string& key, int dims,
                const VolumeLimits& limits, std::vector<double>& sizes) {
  sizes = numbers(path, key, f);
  VolumeGeometry g;
  g.dimensions = dims;
  g.sizes = sizes;
  checkAt(path, f.line, g, limits);
}

double product(const std::vector<double>& v) {
  double p = 1;
  for (double x : v) p *= x;
  return p;
}

/// Where a MetaImage header's samples are: after the header (LOCAL), or in one data file beside
/// it, after its HeaderSize bytes; deflated, or as text where BinaryData is not true (MetaIO takes
/// a value starting T, t or 1 for true, so "0" and "no" are text too; without the key, binary).
/// Lists and numbered patterns of slice files are checked with the header (checkMetaImage).
SampleLayout metaImageSamples(const std::string& path, const std::map<std::string, Field>& fields, uint64_t headerEnd) {
  const auto value = [&](const char* key) { return trimmedValue(fields, key); };
  const auto digits = [](const std::string& v) { return !v.empty() && v.find_first_not_of("0123456789") == std::string::npos; };
  SampleLayout layout;
  const std::string data = value("ElementDataFile");
  if (data.empty() || data.rfind("LIST", 0) == 0 || data.find('%') != std::string::npos) return layout;
  if (data == "LOCAL") {
    layout.file = path, layout.start = headerEnd;
  } else {
    layout.file = sibling(path, data);
    const std::string skip = value("HeaderSize");  // -1: the samples end the file
    if (skip == "-1") layout.fromEnd = true;
    else if (digits(skip)) layout.start = std::stoull(skip);
  }
  const std::string binary = value("BinaryData");
  if (lower(value("CompressedData")) == "true") {
    layout.encoding = SampleLayout::Encoding::Deflated;
    if (const std::string size = value("CompressedDataSize"); digits(size)) layout.length = std::stoull(size);
  } else if (!binary.empty() && binary[0] != 'T' && binary[0] != 't' && binary[0] != '1') {
    layout.encoding = SampleLayout::Encoding::MetaText;
    layout.textReader = "BinaryData = " + io::printable(binary, 20);
  } else {
    layout.encoding = SampleLayout::Encoding::Binary;
  }
  return layout;
}

/// A MetaImage key as MetaIO compares it: read after the white space that leads it, up to its
/// separator or a CR, its ending blanks trimmed, and then taken as a C string, up to its first
/// NUL. So `NDims<NUL>junk` is NDims to it (fuzz_volume_mhd), but blanks just before a NUL stay:
/// `ElementDataFile <NUL>]` is no ElementDataFile (fuzz_volume_mha: the check took it for the
/// header's end, MetaIO read on into a data file pattern and overflowed a buffer).
std::string metaIoKey(const std::string& raw) {
  std::string key = raw.substr(std::min(raw.size(), raw.find_first_not_of(kSpace)));
  key = key.substr(0, key.find('\r'));
  while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
  return key.substr(0, key.find('\0'));
}

/// MetaImage: `Key = value` lines up to ElementDataFile, which comes last.
SampleLayout checkMetaImage(const std::string& path, const VolumeLimits& limits) {
  const std::string h = head(path, 65536);
  // MetaIO reads each key up to the next '=', across line ends, and copies it into a 255-byte
  // field name with strcpy: a longer one overflows it (fuzz_volume_mha; glibc aborts). Keys are
  // short names (DimSize, ElementSpacing), so a long one is refused here.
  for (size_t pos = 0; pos < h.size();) {
    // With no '=' left, MetaIO takes the rest of the file as one key (fuzz_volume_mha: it aborted).
    const size_t eq = std::min(h.find('=', pos), h.size());
    if (eq == h.size() && h.size() - pos <= 200) break;
    if (eq - pos > 200)
      throw InputError(path, at(int(std::count(h.begin(), h.begin() + long(pos), '\n')) + 1),
                       "expected KEY = VALUE, found " + std::to_string(eq - pos) +
                           (eq == h.size() ? " bytes without '='" : " bytes before the next '='"));
    if (metaIoKey(h.substr(pos, eq - pos)) == "ElementDataFile") break;
    const size_t end = h.find('\n', eq);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  std::map<std::string, Field> fields;
  std::istringstream in(h);
  int line = 0;
  uint64_t headerEnd = 0;
  for (std::string text; std::getline(in, text);) {
    ++line;
    headerEnd += text.size() + 1;
    // MetaIO reads a key after any white space up to '=' or ':' (both separate) or the line's
    // end, CR included, and its value after the separators and white space that follow, on later
    // lines if need be. So a key alone on its line takes the value of a later one (fuzz_volume_mhd:
    // `NDims` alone, then `BinaryData =57142857142857`, read as NDims: a hang), as does a key with
    // nothing after its separator: both are refused here, as is a separator with no key.
    const size_t sep = text.find_first_of("=:");
    if (sep == std::string::npos) {
      if (text.find_first_not_of(kSpace) == std::string::npos) continue;
      throw InputError(path, at(line), "expected KEY = VALUE, found a line without '='");
    }
    // A key cut at a NUL as MetaIO cuts it: `NDims<NUL>junk = 3571...` is its NDims
    // (fuzz_volume_mhd: it read 3.6e14 sizes, a hang).
    const std::string key = metaIoKey(text.substr(0, sep));
    if (key.empty())
      throw InputError(path, at(line), std::string("expected KEY = VALUE, found no key before '") + text[sep] + "'");
    // A value ends at a NUL byte too: MetaIO keeps text values as C strings (fuzz_volume_mhd:
    // `ElementDataFile =<NUL><NUL><NUL>\xfb data.raw` was an empty name to it, and it tried to
    // allocate 2^63 bytes), and its numbers stop there.
    const size_t valueStart = text.find_first_not_of(std::string("=:") + kSpace, sep);
    const std::string valueText =
        valueStart == std::string::npos ? "" : text.substr(valueStart, text.find('\0', valueStart) - valueStart);
    if (trim(valueText).empty())
      throw InputError(path, at(line), "'" + key + "' has no value on its line");
    // MetaIO applies every line in turn, so a key given twice is checked here once and used by
    // MetaIO twice: `NDims = 2147483648` and later `NDims = 3` had it read two billion spacings
    // (fuzz_volume_mha, over a minute). No valid header repeats a key.
    if (auto it = fields.find(key); it != fields.end())
      throw InputError(path, at(line), "'" + key + "' given again (first at line " +
                                           std::to_string(it->second.line) + "): expected each key once");
    // MetaIO copies a text value (ObjectType, Comment, AnatomicalOrientation...) into a 255-byte
    // buffer with strcpy as well (fuzz_volume_mha: `ObjectType = Image` and 500 binary bytes;
    // glibc aborts). Numbers are parsed, not copied, so only a long value that is not a list of
    // numbers is refused.
    const std::string value = trim(valueText);
    if (value.size() > 250 && value.find_first_not_of("0123456789+-.eE \t\r") != std::string::npos)
      throw InputError(path, at(line), "'" + key + "' has a value of " + std::to_string(value.size()) +
                                           " bytes: expected at most 250");
    fields[key] = Field{valueText, line};
    if (key == "ElementDataFile") break;
  }
  const auto get = [&](std::initializer_list<const char*> keys) -> const Field* {
    for (const char* k : keys)
      if (auto it = fields.find(k); it != fields.end()) return &it->second;
    return nullptr;
  };
  const SampleLayout layout = metaImageSamples(path, fields, headerEnd);
  const Field* ndims = get({"NDims"});
  if (!ndims) return layout;  // ITK reports a header without NDims
  VolumeGeometry dims;
  dims.dimensions = dimensionCount(path, "NDims", *ndims);
  checkAt(path, ndims->line, dims, limits);
  std::vector<double> sizes;
  if (const Field* f = get({"DimSize"})) checkSizes(path, *f, "DimSize", 3, limits, sizes);
  if (const Field* f = get({"ElementSpacing", "ElementSize"})) {
    VolumeGeometry g;
    g.spacing = numbers(path, "ElementSpacing", *f);
    checkAt(path, f->line, g, limits);
  }
  if (const Field* f = get({"Offset", "Position", "Origin"})) {
    VolumeGeometry g;
    g.origin = numbers(path, "Offset", *f);
    checkAt(path, f->line, g, limits);
  }
  if (const Field* f = get({"TransformMatrix", "Orientation", "Rotation"})) {
    VolumeGeometry g;
    g.direction = numbers(path, "TransformMatrix", *f);
    checkAt(path, f->line, g, limits);
  }
  const Field* data = get({"ElementDataFile"});
  // MetaIO takes a name starting with LIST for a list of data files, one a line after the header
  // (fuzz_volume_mhd: `LIST` and binary bytes, a segmentation fault in MetaIO; listed files that
  // are missing were read as whatever memory held). kinvis does not read such lists.
  if (data && trim(data->value).rfind("LIST", 0) == 0)
    throw InputError(path, at(data->line),
                     "ElementDataFile starts with LIST, a list of data files, which kinvis does not read; "
                     "expected LOCAL or one data file");
  if (sizes.empty() || !data) return layout;
  // MetaIO divides by the size of an element of a type it does not know (fuzz_volume_mha: no
  // ElementType line, a crash): the type must be one of its scalar types.
  static const std::map<std::string, int> kTypeBytes = {
      {"MET_CHAR", 1},  {"MET_UCHAR", 1}, {"MET_SHORT", 2},     {"MET_USHORT", 2},     {"MET_INT", 4},   {"MET_UINT", 4},
      {"MET_LONG", 4},  {"MET_ULONG", 4}, {"MET_LONG_LONG", 8}, {"MET_ULONG_LONG", 8}, {"MET_FLOAT", 4}, {"MET_DOUBLE", 8}};
  const Field* type = get({"ElementType"});
  const std::string typeName = type ? trim(type->value) : "";
  const auto typeBytes = kTypeBytes.find(typeName);
  if (typeBytes == kTypeBytes.end())
    throw InputError(path, type ? at(type->line) : at(data->line),
                     type ? "ElementType = '" + typeName + "': expected a scalar MET_ type (MET_UCHAR, MET_SHORT, MET_FLOAT...)"
                          : "no ElementType before ElementDataFile: expected the samples' MET_ type");
  // MetaIO takes any value starting with T, t or 1 for true (fuzz_volume_mhd: `CompressedData =
  // taFile = 576` was compressed data to it, not to this check): only True and False are read.
  const Field* comp = get({"CompressedData"});
  const std::string compText = comp ? lower(trim(comp->value)) : "false";
  if (compText != "true" && compText != "false")
    throw InputError(path, at(comp->line), "CompressedData = '" + trim(comp->value) + "': expected True or False");
  const bool compressed = compText == "true";
  // MetaIO allocates the CompressedDataSize it is given before reading a byte: at most what the
  // file holds.
  const auto checkStored = [&](uint64_t storedBytes) {
    checkVoxelsFitFile(path, at(data->line), product(sizes), storedBytes, compressed, limits);
    const Field* size = get({"CompressedDataSize"});
    if (!compressed || !size) return;
    const std::vector<double> n = numbers(path, "CompressedDataSize", *size);
    if (n.size() != 1 || !(n[0] >= 0) || n[0] > double(storedBytes))
      throw InputError(path, at(size->line), "CompressedDataSize = '" + trim(size->value) + "': expected at most the " +
                                                 std::to_string(storedBytes) + " bytes of the file");
  };
  const std::string name = trim(data->value);
  if (name == "LOCAL") {
    checkStored(sizeOf(path) - std::min(sizeOf(path), headerEnd));
  } else if (name.find('%') != std::string::npos) {
    // A numbered file list, `slice%03d.raw FIRST LAST [STEP]`. MetaIO hands the pattern to
    // printf as it is: anything but one integer conversion is undefined behaviour there (a
    // fuzzed `%L` made it throw from inside ITK), so only that form goes on.
    static const std::regex pattern(R"(^[^%\s]*%0?[0-9]{0,2}d[^%\s]* +-?[0-9]+ +-?[0-9]+( +-?[0-9]+)?$)");
    if (!std::regex_match(name, pattern))
      throw InputError(path, at(data->line),
                       "ElementDataFile '" + name +
                           "': a file pattern is NAME%0Nd.EXT FIRST LAST [STEP], one %d");
    // MetaIO reads the last axis's slices from files FIRST, FIRST + STEP, ... up to LAST, and
    // without STEP takes (LAST - FIRST) / slices for it. It divides by a step of 0 (a crash:
    // `1 3` for 3 slices, fuzz_volume_mha), reads no file with a negative one from a FIRST above
    // LAST, and leaves the slices past the last file unread: whatever memory held. So the step
    // must be positive, the files must cover every slice, and each file read must be there.
    std::istringstream words(name);
    std::string format;
    long long first = 0, last = 0, step = 0;
    words >> format >> first >> last;
    const bool stepGiven = bool(words >> step);
    // MetaIO reads the numbers into ints: each must be one, so nothing below can overflow.
    const auto isInt = [](long long v) {
      return v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max();
    };
    if (!isInt(first) || !isInt(last) || (stepGiven && !isInt(step)))
      throw InputError(path, at(data->line),
                       "ElementDataFile '" + name + "': expected FIRST, LAST and STEP within a 32-bit int");
    const long long slices = (long long)sizes.back();
    if (!stepGiven) step = (last - first) / slices;
    if (step <= 0 || last < first)
      throw InputError(path, at(data->line),
                       "ElementDataFile '" + name + "': expected FIRST <= LAST and a positive STEP" +
                           (stepGiven ? std::string()
                                      : " (without STEP, MetaIO takes (LAST - FIRST) / " +
                                            std::to_string(slices) + " slices = " + std::to_string(step) + ")"));
    const long long files = 1 + (last - first) / step;
    if (files < slices)
      throw InputError(path, at(data->line),
                       "ElementDataFile '" + name + "' names " + std::to_string(files) + " files: expected one for each of the " +
                           std::to_string(slices) + " slices DimSize gives");
    if (slices > 1000000)
      throw InputError(path, at(data->line),
                       "ElementDataFile '" + name + "': expected at most 10^6 slice files, not " + std::to_string(slices));
    const double sliceSamples = sizes[0] * sizes[1];
    for (long long k = 0; k < slices; ++k) {
      char file[4096];
      std::snprintf(file, sizeof file, format.c_str(), int(first + k * step));
      const std::string slice = sibling(path, file);
      if (!std::filesystem::is_regular_file(slice))
        throw InputError(path, at(data->line),
                         "ElementDataFile's pattern names '" + std::string(file) + "', not a file beside the header");
      // A short slice file left the rest of its slice unread (zeros, or whatever memory held).
      if (compressed)
        checkVoxelsFitFile(slice, "byte 0", sliceSamples, sizeOf(slice), true, limits);
      else if (const uint64_t need = uint64_t(sliceSamples) * uint64_t(typeBytes->second); sizeOf(slice) < need)
        throw InputError(slice, "byte " + std::to_string(sizeOf(slice)),
                         "file is truncated: expected the " + std::to_string(need) + " bytes of one slice (" +
                             std::to_string(uint64_t(sizes[0])) + " x " + std::to_string(uint64_t(sizes[1])) + " " +
                             typeName + ")");
    }
  } else {
    // One data file beside the header, whatever its name holds (MetaIO takes the whole value, a
    // space or a control byte too: fuzz_volume_mha, where the check skipped such a name and ITK
    // allocated 2 GB before finding no file): it must be there, and big enough.
    if (!std::filesystem::is_regular_file(sibling(path, name))) {
      throw InputError(path, at(data->line), "ElementDataFile '" + io::printable(name, 60) + "' is not a file beside the header");
    }
    checkStored(sizeOf(sibling(path, name)));
  }
  return layout;
}

/// A NRRD field's name as NrrdIO knows it: in any case, and in either of its spellings where it
/// has two ("datafile" is "data file", "spacedirections" "space directions").
std::string nrrdFieldName(const std::string& written) {
  static const std::map<std::string, std::string> kOneWord = {
      {"blocksize", "block size"},         {"spacedimension", "space dimension"},
      {"axismins", "axis mins"},           {"axismaxs", "axis maxs"},
      {"spacedirections", "space directions"}, {"centerings", "centers"},
      {"oldmin", "old min"},               {"oldmax", "old max"},
      {"lineskip", "line skip"},           {"byteskip", "byte skip"},
      {"sampleunits", "sample units"},     {"spaceunits", "space units"},
      {"spaceorigin", "space origin"},     {"measurementframe", "measurement frame"},
      {"datafile", "data file"}};
  const std::string name = lower(trim(written));
  const auto it = kOneWord.find(name);
  return it == kOneWord.end() ? name : it->second;
}

/// Where a NRRD's samples are: after the header, or in its one data file; raw, or as text
/// (encoding ascii, text or txt) where no line or byte skip moves them (NrrdIO judges those).
/// Lists and patterns of data files, and the compressed encodings, are left to NrrdIO.
SampleLayout nrrdSamples(const std::string& path, const std::map<std::string, Field>& fields, bool ended,
                         uint64_t headerEnd) {
  const auto value = [&](const char* key) { return trimmedValue(fields, key); };
  SampleLayout layout;
  const std::string encoding = lower(value("encoding"));
  const bool text = encoding == "ascii" || encoding == "text" || encoding == "txt";
  if (encoding != "raw" && !text) return layout;
  const std::string lineSkip = value("line skip");
  if (text && (!value("byte skip").empty() || (!lineSkip.empty() && lineSkip != "0"))) return layout;
  if (const std::string data = value("data file"); !data.empty()) {
    if (data.rfind("LIST", 0) == 0 || data.find('%') != std::string::npos) return layout;
    layout.file = sibling(path, data);
  } else if (ended) {
    layout.file = path, layout.start = headerEnd;
  } else {
    return layout;
  }
  const std::string type = lower(value("type"));
  layout.encoding = text ? SampleLayout::Encoding::NrrdText : SampleLayout::Encoding::Binary;
  layout.integer = type != "float" && type != "double";
  return layout;
}

/// NRRD: a magic line, then `key: value` lines up to a blank line.
SampleLayout checkNrrd(const std::string& path, const VolumeLimits& limits) {
  const std::string h = head(path, 65536);
  if (h.rfind("NRRD", 0) != 0) return {};  // ITK reports the bad magic itself
  std::map<std::string, Field> fields;
  std::istringstream in(h);
  int line = 0;
  uint64_t headerEnd = 0;
  bool ended = false;
  for (std::string text; std::getline(in, text);) {
    ++line;
    headerEnd += text.size() + 1;
    // NrrdIO quotes a line it cannot parse in a 1,025-byte message buffer with sprintf
    // (fuzz_volume_nrrd: a 1,233-byte `encoding&...` line; glibc aborts). It also ends lines at a
    // lone CR. Field lines are short; only comments and key:=value pairs, which it does not
    // quote, may be long. A NUL is refused: NrrdIO reads the line in pieces as C strings, so
    // what it sees of a line holding one is neither the line nor its part before the NUL
    // (fuzz_volume_nrrd: a ":=" after a NUL was not there for it, and a line was quoted whole).
    if (const size_t nul = text.find('\0'); nul != std::string::npos)
      throw InputError(path, at(line), "a NUL byte at character " + std::to_string(nul + 1) + " of the header line; expected text");
    for (size_t from = 0; from <= text.size();) {
      const size_t to = std::min(text.find('\r', from), text.size());
      const std::string piece = text.substr(from, to - from);
      // NrrdIO reads a line as key:=value only when its ":=" comes before its first ": " (it
      // looks for ":=" in the words before that only); a ":=" after it is part of a field's value
      // (fuzz_volume_nrrd: `space: …:=…`, 2,356 bytes, was quoted as a bad space).
      const size_t keySeparator = piece.find(":="), fieldSeparator = piece.find(": ");
      const bool keyValue = keySeparator != std::string::npos && keySeparator < fieldSeparator;
      if (piece.size() > 900 && piece.rfind('#', 0) != 0 && !keyValue)
        throw InputError(path, at(line), "a header line of " + std::to_string(piece.size()) +
                                             " bytes: expected at most 900 (or a comment, or a key:=value pair)");
      from = to + 1;
    }
    if (line == 1 || text.rfind('#', 0) == 0) continue;
    if (trim(text).empty()) {
      ended = true;
      break;
    }
    const size_t colon = text.find(": ");
    if (colon == std::string::npos) continue;
    fields[nrrdFieldName(text.substr(0, colon))] = Field{text.substr(colon + 2), line};
  }
  const auto get = [&](const char* k) -> const Field* {
    auto it = fields.find(k);
    return it == fields.end() ? nullptr : &it->second;
  };
  const SampleLayout layout = nrrdSamples(path, fields, ended, headerEnd);
  const Field* dimension = get("dimension");
  if (!dimension) return layout;
  VolumeGeometry dims;
  dims.dimensions = dimensionCount(path, "dimension", *dimension);
  checkAt(path, dimension->line, dims, limits);
  std::vector<double> sizes;
  if (const Field* f = get("sizes")) checkSizes(path, *f, "sizes", 3, limits, sizes);
  if (const Field* f = get("spacings")) {
    VolumeGeometry g;
    g.spacing = numbers(path, "spacings", *f);
    checkAt(path, f->line, g, limits);
  }
  // ITK's reader takes the voxel size from spacings or space directions only: a file that gives
  // its extent by axis mins and maxs alone loaded with voxels of 1 (the shape out of proportion).
  if (const Field* f = get("axis mins") ? get("axis mins") : get("axis maxs");
      f && !get("spacings") && !get("space directions"))
    throw InputError(path, at(f->line), "axis mins and maxs without spacings or space directions: kinvis's NRRD "
                                        "reader (ITK) does not take the voxel size from them; expected spacings");
  if (const Field* f = get("space origin")) {
    VolumeGeometry g;
    g.origin = numbers(path, "space origin", *f);
    checkAt(path, f->line, g, limits);
  }
  if (const Field* f = get("space directions");
      f && lower(f->value).find("none") == std::string::npos) {
    const std::vector<double> v = numbers(path, "space directions", *f);
    if (v.size() != 9)
      throw InputError(path, at(f->line), "space directions: expected 3 vectors of 3 numbers");
    // Axis a's vector is column a; its length is the spacing.
    VolumeGeometry g;
    g.spacing.resize(3);
    g.direction.resize(9);
    for (int a = 0; a < 3; ++a) {
      const double* c = &v[size_t(3 * a)];
      g.spacing[size_t(a)] = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
      for (int r = 0; r < 3; ++r) g.direction[size_t(3 * r + a)] = c[r] / g.spacing[size_t(a)];
    }
    if (std::all_of(g.spacing.begin(), g.spacing.end(),
                    [&](double s) { return s >= limits.minSpacing; }))
      checkAt(path, f->line, g, limits);
    else
      checkAt(path, f->line, VolumeGeometry{3, {}, g.spacing, {}, {}}, limits);
  }
  if (sizes.empty()) return layout;
  const Field* enc = get("encoding");
  const std::string encoding = enc ? lower(trim(enc->value)) : "raw";
  const bool compressed = !(encoding == "raw" || encoding == "ascii" || encoding == "text" ||
                            encoding == "txt" || encoding == "hex");
  if (const Field* data = get("data file")) {
    const std::string name = trim(data->value);
    if (name.find("LIST") != 0 && name.find('%') == std::string::npos && name.find(' ') == std::string::npos &&
        std::filesystem::exists(sibling(path, name)))
      checkVoxelsFitFile(path, at(data->line), product(sizes), sizeOf(sibling(path, name)), compressed, limits);
  } else if (ended) {
    checkVoxelsFitFile(path, at(line), product(sizes),
                       sizeOf(path) - std::min(sizeOf(path), headerEnd), compressed, limits);
  }
  return layout;
}

/// NIfTI-1: the 348-byte header (from the gzip stream for .nii.gz).
SampleLayout checkNifti(const std::string& path, bool gz, const VolumeLimits& limits) {
  unsigned char hdr[348];
  size_t got = 0;
  if (gz) {
    gzFile f = gzopen(path.c_str(), "rb");
    if (!f) return {};
    const int n = gzread(f, hdr, sizeof hdr);
    int code = Z_OK;
    std::string why = n < 0 ? gzerror(f, &code) : "";
    if (const size_t colon = why.rfind(": "); colon != std::string::npos) why = why.substr(colon + 2);  // less the path
    gzclose(f);
    if (n < 0) throw InputError(path, "", "the gzip stream is damaged (" + why + ")");
    got = size_t(n);
  } else {
    const std::string h = head(path, sizeof hdr);
    got = h.size();
    std::memcpy(hdr, h.data(), got);
  }
  if (got < sizeof hdr)
    throw InputError(path, "byte " + std::to_string(got),
                     "file is truncated: expected a 348-byte NIfTI header");
  // The byte order from sizeof_hdr (348), or else as niftilib takes it, from dim[0] (1 to 7):
  // niftilib does not insist on sizeof_hdr (fuzz_volume_nii: sizeof_hdr 33554780 was left to ITK
  // by this check, and a NaN in its sform made ITK's matrix code abort). With neither, niftilib
  // finds no NIfTI-1 header either and ITK says so.
  int32_t sizeofHdr;
  std::memcpy(&sizeofHdr, hdr, 4);
  int16_t dim0Raw;
  std::memcpy(&dim0Raw, hdr + 40, 2);
  const auto axes = [](int16_t d) { return d >= 1 && d <= 7; };
  const int16_t dim0Swapped = int16_t(__builtin_bswap16(uint16_t(dim0Raw)));
  bool swap = false;
  if (sizeofHdr == 348) swap = false;
  else if (__builtin_bswap32(uint32_t(sizeofHdr)) == 348) swap = true;
  else if (axes(dim0Raw)) swap = false;
  else if (axes(dim0Swapped)) swap = true;
  else return {};
  const auto i16 = [&](size_t off) {
    uint16_t v;
    std::memcpy(&v, hdr + off, 2);
    return int16_t(swap ? __builtin_bswap16(v) : v);
  };
  const auto f32 = [&](size_t off) {
    uint32_t v;
    std::memcpy(&v, hdr + off, 4);
    if (swap) v = __builtin_bswap32(v);
    float f;
    std::memcpy(&f, &v, 4);
    return double(f);
  };
  const auto byte = [](size_t off) { return "byte " + std::to_string(off); };
  // dim[0] axes; 4-D and up count as 3-D only when every axis past the third has one sample.
  const int dim0 = i16(40);
  if (dim0 < 1 || dim0 > 7)
    throw InputError(path, byte(40),
                     "dim[0] = " + std::to_string(dim0) + ": expected 3 (a 3-D volume)");
  VolumeGeometry dims;
  dims.dimensions = std::min(dim0, 3);
  for (int a = 4; a <= dim0; ++a)
    if (i16(40 + 2 * size_t(a)) > 1) dims.dimensions = dim0;
  checkVolumeGeometry(path, byte(40), dims, limits);
  dims.sizes = {double(i16(42)), double(i16(44)), double(i16(46))};
  checkVolumeGeometry(path, byte(42), dims, limits);
  // pixdim[1..3]: the sign is the qfac's business and 0 is read as 1, so only the magnitude counts.
  VolumeGeometry spacing;
  for (size_t a = 1; a <= 3; ++a) {
    const double p = std::fabs(f32(76 + 4 * a));
    spacing.spacing.push_back(p == 0 ? 1.0 : p);
  }
  checkVolumeGeometry(path, byte(80), spacing, limits);
  if (i16(252) > 0) {
    VolumeGeometry q;
    q.origin = {f32(268), f32(272), f32(276)};
    checkVolumeGeometry(path, byte(268), q, limits);
    const double b = f32(256), c = f32(260), d = f32(264);
    if (!std::isfinite(b) || !std::isfinite(c) || !std::isfinite(d) ||
        b * b + c * c + d * d > 1 + 1e-3)
      throw InputError(path, byte(256),
                       "quatern_b/c/d: expected a finite unit quaternion (b² + c² + d² ≤ 1)");
  }
  if (i16(254) > 0) {
    VolumeGeometry s;
    s.origin = {f32(292), f32(308), f32(324)};
    checkVolumeGeometry(path, byte(280), s, limits);
    for (size_t a = 0; a < 3; ++a) {
      double n2 = 0;
      for (size_t r = 0; r < 3; ++r) n2 += f32(280 + 16 * r + 4 * a) * f32(280 + 16 * r + 4 * a);
      VolumeGeometry col;
      col.spacing = {std::sqrt(n2), 1, 1};
      checkVolumeGeometry(path, byte(280), col, limits);
    }
  }
  const double offset = f32(108);
  const uint64_t bytes = sizeOf(path);
  const uint64_t start = !gz && offset >= 348 && offset < double(bytes) ? uint64_t(offset) : 0;
  checkVoxelsFitFile(path, byte(42), product(dims.sizes), bytes - start, gz, limits);
  // The samples: bitpix each from vox_offset, in the gzip stream of the whole file for .nii.gz.
  // Not ITK's image size: with a scl_slope or scl_inter ITK reads them into floats, and a CT
  // with scl_inter -1024 was refused as truncated at twice its length.
  const int bitpix = i16(72);
  SampleLayout layout;
  if (!(offset >= 348 && offset < 1e9) || bitpix <= 0 || bitpix % 8 != 0) return layout;  // ITK judges
  layout.encoding = gz ? SampleLayout::Encoding::Deflated : SampleLayout::Encoding::Binary;
  layout.sampleBytes = uint64_t(bitpix / 8);
  if (gz) layout.before = uint64_t(offset), layout.members = true;
  else layout.start = uint64_t(offset);
  return layout;
}

/// VTK legacy STRUCTURED_POINTS, read as ITK's VTKImageIO reads it (fuzz_volume_vtk: the check
/// took keywords as the first word of a line, ITK finds them anywhere in it: `DDIMENSIONS 8 8
/// 8428564I1)` and `S scalars float 1` made ITK allocate 2.2 GB for a 155-byte file). ITK reads
/// non-empty lines in lower case: the fourth must name structured_points; the fifth holds
/// "dimensions" and three sizes after its first word (`%*s %u %u %u`); each later line is
/// spacing (or aspect_ratio), else origin, each three numbers after the first word, else the
/// attribute (vector, color_scalars, scalars or tensors) that ends the header, with a
/// lookup_table line after it. The samples follow that line, binary or as text as the third line
/// says.
SampleLayout checkVtk(const std::string& path, const VolumeLimits& limits) {
  const std::string h = head(path, 65536);
  size_t pos = 0;
  int line = 0;
  // The next non-empty line in lower case, as ITK's GetNextLine gives it; false at the end of
  // what was read (ITK says what is wrong there).
  std::string text;
  const auto next = [&] {
    while (pos < h.size()) {
      const size_t end = std::min(h.find('\n', pos), h.size());
      text = lower(h.substr(pos, end - pos));
      pos = end + 1;
      ++line;
      if (!text.empty()) return true;
    }
    return false;
  };
  const auto contains = [&](const char* word) { return text.find(word) != std::string::npos; };
  // Three numbers after the line's first word, as ITK's sscanf reads them.
  const auto three = [&](const char* what) {
    double v[3];
    if (std::sscanf(text.c_str(), "%*s %lf %lf %lf", v, v + 1, v + 2) != 3)
      throw InputError(path, at(line), std::string(what) + ": expected three numbers after the keyword");
    return std::vector<double>{v[0], v[1], v[2]};
  };
  if (!next()) return {};
  const bool vtkFile = text.rfind("# vtk datafile version", 0) == 0;
  std::string storage;  // the third line: ascii or binary
  for (int k = 1; k < 4; ++k) {
    if (!next()) return {};
    if (k == 2) storage = text;
  }
  // ITK refuses every other dataset; where the file is VTK, say why (its reader's refusal read
  // "not a VTK legacy file", under a first line that was one).
  if (!contains("structured_points")) {
    if (!vtkFile) return {};
    throw InputError(path, at(line), "'" + io::printable(text, 40) + "': kinvis reads VTK volumes of DATASET "
                                     "STRUCTURED_POINTS (a regular grid) only; expected STRUCTURED_POINTS");
  }
  if (!next() || !contains("dimensions")) return {};
  unsigned dims[3];
  if (std::sscanf(text.c_str(), "%*s %u %u %u", dims, dims + 1, dims + 2) != 3)
    throw InputError(path, at(line), "DIMENSIONS: expected three sizes after the keyword");
  VolumeGeometry sizes;
  sizes.sizes = {double(dims[0]), double(dims[1]), double(dims[2])};
  checkAt(path, line, sizes, limits);
  while (next()) {
    VolumeGeometry g;
    if (contains("spacing") || contains("aspect_ratio")) {
      g.spacing = three("SPACING");
      checkAt(path, line, g, limits);
    } else if (contains("origin")) {
      g.origin = three("ORIGIN");
      checkAt(path, line, g, limits);
    } else if (contains("cell_data")) {
      // ITK reads the samples as one per point whatever the file says: 7x7x7 cell values on an
      // 8x8x8 grid left the last third of the volume unread.
      throw InputError(path, at(line), "CELL_DATA: kinvis reads samples at the grid's points; expected POINT_DATA");
    } else if (contains("point_data")) {
      unsigned long long n = 0;
      if (std::sscanf(text.c_str(), "%*s %llu", &n) != 1 || double(n) != product(sizes.sizes))
        throw InputError(path, at(line), "POINT_DATA: expected " + std::to_string(uint64_t(product(sizes.sizes))) +
                                             " samples, the product of DIMENSIONS");
    } else if (contains("vector") || contains("scalars") || contains("tensors")) {
      const size_t afterAttribute = pos;
      const int attributeLine = line;
      if (!(next() && contains("lookup_table"))) pos = afterAttribute;
      // Binary samples take at least one byte each, ASCII ones two.
      checkVoxelsFitFile(path, at(attributeLine), product(sizes.sizes), sizeOf(path) - std::min<uint64_t>(sizeOf(path), pos),
                         false, limits);
      SampleLayout layout;
      layout.file = path, layout.start = pos;
      if (storage.find("binary") != std::string::npos) {
        layout.encoding = SampleLayout::Encoding::Binary;
      } else if (storage.find("ascii") != std::string::npos) {
        // ITK left the samples after a missing or unreadable number 0 (a third of a volume whose
        // text ran out, or held `abc` or `1,5`, read as zeros).
        layout.encoding = SampleLayout::Encoding::MetaText;
        layout.textReader = "ASCII VTK";
      }
      return layout;
    }
  }
  // The whole file read and no attribute: ITK's message was "Premature EOF in reading a line".
  if (h.size() == sizeOf(path))
    throw InputError(path, at(line), "no SCALARS in the file (FIELD arrays are not read); expected POINT_DATA with SCALARS");
  return {};
}

}  // namespace

SampleLayout preflightVolumeHeader(const std::string& path, const VolumeLimits& limits) {
  const std::string l = lower(path);
  if (endsWith(l, ".mha") || endsWith(l, ".mhd")) return checkMetaImage(path, limits);
  if (endsWith(l, ".nrrd") || endsWith(l, ".nhdr")) return checkNrrd(path, limits);
  if (endsWith(l, ".nii")) return checkNifti(path, false, limits);
  if (endsWith(l, ".nii.gz")) return checkNifti(path, true, limits);
  if (endsWith(l, ".vtk")) return checkVtk(path, limits);
  if (endsWith(l, ".dcm")) checkDicomLengths(path);
  return {};
}

}  // namespace kinvis
