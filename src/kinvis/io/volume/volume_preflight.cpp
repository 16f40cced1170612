#include "kinvis/io/volume/volume_preflight.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <charconv>
#include <fstream>
#include <optional>
#include <string_view>
#include <vector>

#include <zlib.h>

#include "kinvis/core/error.hpp"
#include "kinvis/io/quoted_text.hpp"
#include "kinvis/io/volume/volume_file_text.hpp"

namespace kinvis {
namespace {

using namespace volume_file;


/// Value after "key" up to the end of its line (trimmed), or "" when absent.
std::string field(const std::string& header, const std::string& key) {
  const size_t k = header.find(key);
  if (k == std::string::npos) return "";
  size_t a = k + key.size();
  size_t e = header.find('\n', a);
  std::string v = header.substr(a, e == std::string::npos ? std::string::npos : e - a);
  while (!v.empty() && (v.front() == ' ' || v.front() == '=' || v.front() == ':')) v.erase(v.begin());
  while (!v.empty() && (v.back() == ' ' || v.back() == '\r')) v.pop_back();
  return v;
}

/// The value of a MetaImage header's `KEY = VALUE` (or `KEY: VALUE`) line, trimmed; "" when the
/// key is absent. The key must be a line's whole first word: CompressedData is not
/// CompressedDataSize.
std::string metaValue(const std::string& header, const std::string& key) {
  const std::string h = "\n" + header;
  for (size_t k = h.find("\n" + key); k != std::string::npos; k = h.find("\n" + key, k + 1)) {
    size_t a = k + 1 + key.size();
    while (a < h.size() && (h[a] == ' ' || h[a] == '\t')) ++a;
    if (a >= h.size() || (h[a] != '=' && h[a] != ':')) continue;
    const size_t end = std::min(h.find('\n', a), h.size());
    std::string v = h.substr(a + 1, end - a - 1);
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.erase(v.begin());
    while (!v.empty() && (v.back() == ' ' || v.back() == '\t' || v.back() == '\r')) v.pop_back();
    return v;
  }
  return "";
}

void check(const std::string& path, size_t fileBytes, size_t dataStart, size_t imageBytes) {
  if (fileBytes >= dataStart + imageBytes) return;
  throw InputError(path, "byte " + std::to_string(fileBytes),
                   "file is truncated: expected " + std::to_string(imageBytes) + " bytes of samples after byte " +
                       std::to_string(dataStart) + ", the file ends after " +
                       std::to_string(fileBytes > dataStart ? fileBytes - dataStart : 0));
}

/// MetaIO inflates compressed samples (zlib or gzip) and ignores zlib's errors: a damaged or cut
/// stream left the rest of the volume whatever memory held (values 0..241 for samples of
/// 1..200). So the stream, `length` bytes of `path` from `start` (to the end when 0), must
/// inflate without an error, its checksum included where the file holds it, to at least
/// imageBytes. With `members`, gzip members that follow one another are one stream, as gzread
/// (and so ITK's NIfTI reader, which likewise read a cut or damaged .nii.gz without a word) reads
/// them.
void checkInflates(const std::string& path, uint64_t start, uint64_t length, uint64_t imageBytes,
                   bool members = false) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(std::streamoff(start));
  uint64_t left = length > 0 ? length : sizeOf(path) - std::min(sizeOf(path), start);
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw InputError(path, "", "cannot inflate: out of memory");
  std::vector<unsigned char> input(1 << 20), output(1 << 20);
  uint64_t produced = 0;
  int rc = Z_OK;
  // Past the image's bytes too, to the stream's end, whose checksum catches damage that still
  // inflates (MetaIO stops at the image's bytes and would use them); the rest is not kept.
  while (rc != Z_STREAM_END) {
    if (z.avail_in == 0) {
      if (left == 0) break;
      in.read(reinterpret_cast<char*>(input.data()), std::streamsize(std::min<uint64_t>(input.size(), left)));
      const auto got = uint64_t(in.gcount());
      if (got == 0) break;
      left -= got;
      z.next_in = input.data();
      z.avail_in = unsigned(got);
    }
    z.next_out = output.data();
    z.avail_out = unsigned(output.size());
    rc = inflate(&z, Z_NO_FLUSH);
    produced += uint64_t(z.next_out - output.data());
    if (rc == Z_STREAM_END && members && (z.avail_in > 0 || left > 0) && produced < imageBytes) {
      inflateReset(&z);
      rc = Z_OK;
    }
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
      const std::string why = z.msg ? z.msg : "error " + std::to_string(rc);
      inflateEnd(&z);
      throw InputError(path, "byte " + std::to_string(start + z.total_in),
                       produced >= imageBytes
                           ? "compressed samples are damaged: the stream's checksum does not match (" + why + ")"
                           : "compressed samples are damaged (" + why + ") after " + std::to_string(produced) +
                                 " of the " + std::to_string(imageBytes) + " bytes");
    }
  }
  inflateEnd(&z);
  if (produced < imageBytes)
    throw InputError(path, "byte " + std::to_string(start + z.total_in),
                     "compressed samples " + std::string(rc == Z_STREAM_END ? "end" : "are cut short") + " after " +
                         std::to_string(produced) + " of the " + std::to_string(imageBytes) + " bytes");
}

/// MetaIO reads BinaryData = False samples as text, one number after another, and leaves the rest
/// 0 when the text runs out or holds something else (a binary file so read was all zeros); so
/// does ITK's VTK reader with ASCII ones. So the text from `start` must begin with `samples`
/// numbers. `reader` names the setting in the message.
void checkAsciiSamples(const std::string& path, uint64_t start, uint64_t samples,
                       const std::string& reader = "BinaryData = False") {
  std::ifstream in(path, std::ios::binary);
  in.seekg(std::streamoff(start));
  std::string word;
  for (uint64_t n = 0; n < samples; ++n) {
    if (!(in >> word))
      throw InputError(path, "", "holds " + std::to_string(n) + " of the " + std::to_string(samples) +
                                     " samples " + reader + " reads as text");
    double v = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), v);
    if (error != std::errc() || end != word.data() + word.size())
      throw InputError(path, "sample " + std::to_string(n + 1),
                       "'" + io::printable(word, 20) + "' is not a number (" + reader + " reads the samples as text)");
  }
}

/// NrrdIO reads ASCII samples (encoding ascii, text or txt) a word at a time with fscanf("%s")
/// into a 1,024-byte buffer on the stack: a longer word (values joined by commas, "1,2,3,...")
/// overflowed it and the program aborted ("stack smashing detected"). It then reads each word
/// with sscanf, which takes what it can: "7,25" or "7x" was 7, and "7.5" in an integer type 7.
/// It passes over a lone "," and commas before a value, and ignores what follows the values. So
/// from `start` the text must hold exactly `samples` values, each a whole number (an integer for
/// the integer types), in words of at most 1,024 characters.
void checkNrrdAsciiSamples(const std::string& path, uint64_t start, uint64_t samples, bool integer) {
  constexpr size_t kMaxWord = 1024;
  std::ifstream in(path, std::ios::binary);
  in.seekg(std::streamoff(start));
  std::vector<char> buffer(1 << 20);
  std::string word;
  uint64_t values = 0;
  auto judge = [&] {
    if (word.empty()) return;
    const std::string taken = std::move(word);
    word.clear();
    std::string_view v(taken);
    if (taken.size() > kMaxWord)
      throw InputError(path, "sample " + std::to_string(values + 1),
                       "a word of more than 1024 characters ('" + io::printable(taken, 20) +
                           "'); expected values of at most 1024 characters, separated by blanks");
    if (v.find_first_not_of(',') == std::string_view::npos) return;  // a lone comma
    v.remove_prefix(v.find_first_not_of(','));
    if (values == samples)
      throw InputError(path, "sample " + std::to_string(values + 1),
                       "more values than the " + std::to_string(samples) + " samples the header declares");
    if (!v.empty() && v[0] == '+') v.remove_prefix(1);
    bool whole = false;
    if (integer) {
      int64_t i = 0;
      const auto [end, error] = std::from_chars(v.data(), v.data() + v.size(), i);
      whole = error == std::errc() && end == v.data() + v.size();
    } else {
      double d = 0;
      const auto [end, error] = std::from_chars(v.data(), v.data() + v.size(), d);
      whole = error == std::errc() && end == v.data() + v.size();
    }
    if (!whole)
      throw InputError(path, "sample " + std::to_string(values + 1),
                       "'" + io::printable(v, 20) + "' is not " + (integer ? "a whole number" : "a number") +
                           " (NrrdIO would read what it can of it); expected " +
                           (integer ? "integers for the header's type" : "numbers with a decimal point"));
    ++values;
  };
  while (in) {
    in.read(buffer.data(), std::streamsize(buffer.size()));
    const std::streamsize got = in.gcount();
    for (std::streamsize k = 0; k < got; ++k) {
      const char c = buffer[size_t(k)];
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
        judge();
      } else if (word.size() <= kMaxWord) {
        word += c;
      } else {
        judge();  // throws: the word is too long already
      }
    }
  }
  judge();
  if (values < samples)
    throw InputError(path, "", "holds " + std::to_string(values) + " of the " + std::to_string(samples) +
                                   " samples its header declares as text");
}

/// Where a NIfTI-1 file's samples are and how many bytes they take as stored: vox_offset, and
/// the samples at bitpix each. Not ITK's image size: with a scl_slope or scl_inter ITK reads
/// them into floats, and a CT with scl_inter -1024 was refused as truncated at twice its length.
struct NiftiLayout {
  uint64_t offset = 0, bytes = 0;
};
std::optional<NiftiLayout> niftiLayout(const std::string& hdr, uint64_t samples) {
  int32_t sizeofHdr;
  std::memcpy(&sizeofHdr, hdr.data(), 4);
  const bool swap = sizeofHdr != 348;
  unsigned char b[4];
  std::memcpy(b, hdr.data() + 108, 4);
  if (swap) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
  float offset;
  std::memcpy(&offset, b, 4);
  unsigned char p[2];
  std::memcpy(p, hdr.data() + 72, 2);
  if (swap) std::swap(p[0], p[1]);
  int16_t bitpix;
  std::memcpy(&bitpix, p, 2);
  if (!(offset >= 348 && offset < 1e9f) || bitpix <= 0 || bitpix % 8 != 0) return std::nullopt;  // ITK judges
  return NiftiLayout{uint64_t(offset), samples * uint64_t(bitpix / 8)};
}

}  // namespace

void preflightVolumeFile(const std::string& path, size_t imageBytes, size_t samples) {
  const std::string l = lower(path);
  const size_t bytes = sizeOf(path);
  const std::string h = head(path, 65536);
  if (endsWith(l, ".nrrd") || endsWith(l, ".nhdr")) {
    if (h.rfind("NRRD", 0) != 0) return;  // ITK reports the bad magic itself
    const std::string enc = lower(field(h, "\nencoding"));
    const bool ascii = enc == "ascii" || enc == "text" || enc == "txt";
    if (enc != "raw" && !ascii) return;
    // ASCII samples start after the header, unless a byte or line skip moves them: NrrdIO
    // judges those alone.
    const std::string lineSkip = field(h, "\nline skip"), byteSkip = field(h, "\nbyte skip");
    if (ascii && (!byteSkip.empty() || (!lineSkip.empty() && lineSkip != "0"))) return;
    const std::string type = lower(field(h, "\ntype"));
    const bool integer = type != "float" && type != "double";
    const std::string data = field(h, "\ndata file");
    if (!data.empty()) {
      if (data.find("LIST") == 0 || data.find('%') != std::string::npos) return;
      const std::string dpath = sibling(path, data);
      if (ascii) return checkNrrdAsciiSamples(dpath, 0, samples, integer);
      check(dpath, sizeOf(dpath), 0, imageBytes);
      return;
    }
    size_t end = h.find("\n\n");
    const size_t crlf = h.find("\r\n\r\n");
    if (crlf != std::string::npos && (end == std::string::npos || crlf < end)) end = crlf + 2;
    if (end == std::string::npos) return;
    if (ascii) return checkNrrdAsciiSamples(path, end + 2, samples, integer);
    check(path, bytes, end + 2, imageBytes);
  } else if (endsWith(l, ".mha") || endsWith(l, ".mhd")) {
    const std::string data = metaValue(h, "ElementDataFile");
    if (data.empty()) return;
    // Where the samples are: after the header (LOCAL), or in one file beside it; patterns and
    // lists of slice files are checked with the header (volume_header.cpp).
    std::string file;
    uint64_t start = 0;
    if (data == "LOCAL") {
      const size_t at = ("\n" + h).find("\nElementDataFile");
      const size_t e = at == std::string::npos ? at : h.find('\n', at);
      if (e == std::string::npos) return;
      file = path, start = e + 1;
    } else if (data.rfind("LIST", 0) != 0 && data.find('%') == std::string::npos) {
      file = sibling(path, data);
      // HeaderSize = N skips N bytes of the data file (-1: the samples end the file).
      const std::string skip = metaValue(h, "HeaderSize");
      if (skip == "-1") start = sizeOf(file) >= imageBytes ? sizeOf(file) - imageBytes : 0;
      else if (!skip.empty() && std::all_of(skip.begin(), skip.end(), ::isdigit)) start = std::stoull(skip);
    } else {
      return;
    }
    if (lower(metaValue(h, "CompressedData")) == "true") {
      const std::string size = metaValue(h, "CompressedDataSize");
      const uint64_t length = !size.empty() && std::all_of(size.begin(), size.end(), ::isdigit) ? std::stoull(size) : 0;
      return checkInflates(file, start, length, imageBytes);
    }
    if (lower(metaValue(h, "BinaryData")) == "false") return checkAsciiSamples(file, start, samples);
    check(file, sizeOf(file), start, imageBytes);
  } else if (endsWith(l, ".nii.gz") || endsWith(l, ".nii")) {
    // The samples after vox_offset (in the gzip stream of the whole file for .nii.gz).
    const bool gz = endsWith(l, ".nii.gz");
    std::string hdr = gz ? std::string(348, '\0') : h.substr(0, 348);
    if (gz) {
      gzFile f = gzopen(path.c_str(), "rb");
      if (!f) return;
      const int got = gzread(f, hdr.data(), 348);
      gzclose(f);
      if (got != 348) return checkInflates(path, 0, 0, 348, true);
    } else if (hdr.size() < 348) {
      throw InputError(path, "byte " + std::to_string(h.size()), "file is truncated: expected a 348-byte NIfTI header");
    }
    const std::optional<NiftiLayout> layout = niftiLayout(hdr, samples);
    if (!layout) return;
    if (gz) return checkInflates(path, 0, 0, layout->offset + layout->bytes, true);
    check(path, bytes, size_t(layout->offset), size_t(layout->bytes));
  } else if (endsWith(l, ".vtk")) {
    // The samples follow the LOOKUP_TABLE line, or the SCALARS line where there is none (ITK
    // reads keywords in lower case, anywhere in a line).
    const std::string lh = lower(h);
    // The third line says ASCII or BINARY, as ITK reads it.
    const size_t second = lh.find('\n'), third = second == std::string::npos ? second : lh.find('\n', second + 1);
    const std::string kind = third == std::string::npos ? "" : lh.substr(third + 1, lh.find('\n', third + 1) - third - 1);
    size_t k = lh.find("lookup_table");
    if (k == std::string::npos) k = lh.find("scalars");
    if (k == std::string::npos) return;
    const size_t e = h.find('\n', k);
    if (e == std::string::npos) return;
    if (kind.find("binary") != std::string::npos) return check(path, bytes, e + 1, imageBytes);
    // ASCII: ITK left the samples after a missing or unreadable number 0 (a third of a volume
    // whose text ran out, or held `abc` or `1,5`, read as zeros).
    if (kind.find("ascii") != std::string::npos) checkAsciiSamples(path, e + 1, samples, "ASCII VTK");
  }
}

}  // namespace kinvis
