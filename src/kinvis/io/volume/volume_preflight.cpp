#include "kinvis/io/volume/volume_preflight.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <string_view>
#include <vector>

#include <zlib.h>

#include "kinvis/core/error.hpp"
#include "kinvis/io/quoted_text.hpp"
#include "kinvis/io/volume/volume_file_text.hpp"

namespace kinvis {
namespace {

using namespace volume_file;

void check(const std::string& path, uint64_t fileBytes, uint64_t dataStart, uint64_t imageBytes) {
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

/// Whether `word` is one number and nothing else: an integer where `integer`, else a decimal
/// number (from_chars: no locale, no leading '+', which callers strip where their reader takes it).
bool isNumber(std::string_view word, bool integer) {
  const char* end = word.data() + word.size();
  if (integer) {
    int64_t i = 0;
    const auto [stop, error] = std::from_chars(word.data(), end, i);
    return error == std::errc() && stop == end;
  }
  double d = 0;
  const auto [stop, error] = std::from_chars(word.data(), end, d);
  return error == std::errc() && stop == end;
}

/// MetaIO reads BinaryData = False samples as text, one number after another, and leaves the rest
/// 0 when the text runs out or holds something else (a binary file so read was all zeros); so
/// does ITK's VTK reader with ASCII ones. So the text from `start` must begin with `samples`
/// numbers. `reader` names the setting in the message.
void checkAsciiSamples(const std::string& path, uint64_t start, uint64_t samples, const std::string& reader) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(std::streamoff(start));
  std::string word;
  for (uint64_t n = 0; n < samples; ++n) {
    if (!(in >> word))
      throw InputError(path, "", "holds " + std::to_string(n) + " of the " + std::to_string(samples) +
                                     " samples " + reader + " reads as text");
    if (!isNumber(word, false))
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
  uint64_t values = 0;
  // A word is read to one character past the longest NrrdIO takes, so a longer one is seen
  // without holding it whole.
  for (std::string word; in >> std::setw(kMaxWord + 1) >> word;) {
    const auto where = [&] { return "sample " + std::to_string(values + 1); };
    if (word.size() > kMaxWord)
      throw InputError(path, where(), "a word of more than 1024 characters ('" + io::printable(word, 20) +
                                          "'); expected values of at most 1024 characters, separated by blanks");
    std::string_view v(word);
    if (v.find_first_not_of(',') == std::string_view::npos) continue;  // a lone comma
    v.remove_prefix(v.find_first_not_of(','));
    if (values == samples)
      throw InputError(path, where(), "more values than the " + std::to_string(samples) + " samples the header declares");
    if (v[0] == '+') v.remove_prefix(1);
    if (!isNumber(v, integer))
      throw InputError(path, where(),
                       "'" + io::printable(v, 20) + "' is not " + (integer ? "a whole number" : "a number") +
                           " (NrrdIO would read what it can of it); expected " +
                           (integer ? "integers for the header's type" : "numbers with a decimal point"));
    ++values;
  }
  if (values < samples)
    throw InputError(path, "", "holds " + std::to_string(values) + " of the " + std::to_string(samples) +
                                   " samples its header declares as text");
}

}  // namespace

void checkSamples(const std::string& path, const SampleLayout& layout, size_t imageBytes, size_t samples) {
  using Encoding = SampleLayout::Encoding;
  const std::string& file = layout.file.empty() ? path : layout.file;
  const uint64_t stored = layout.sampleBytes > 0 ? uint64_t(samples) * layout.sampleBytes : uint64_t(imageBytes);
  switch (layout.encoding) {
    case Encoding::Unchecked:
      return;
    case Encoding::Binary: {
      const uint64_t bytes = sizeOf(file);
      const uint64_t start = layout.fromEnd ? (bytes >= stored ? bytes - stored : 0) : layout.start;
      return check(file, bytes, start, stored);
    }
    case Encoding::Deflated:
      return checkInflates(file, layout.start, layout.length, layout.before + stored, layout.members);
    case Encoding::MetaText:
      return checkAsciiSamples(file, layout.start, samples, layout.textReader);
    case Encoding::NrrdText:
      return checkNrrdAsciiSamples(file, layout.start, samples, layout.integer);
  }
}

}  // namespace kinvis
