#include "kinvis/io/volume/volume_preflight.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "kinvis/core/error.hpp"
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

void check(const std::string& path, size_t fileBytes, size_t dataStart, size_t imageBytes) {
  if (fileBytes >= dataStart + imageBytes) return;
  throw InputError(path, "byte " + std::to_string(fileBytes),
                   "file is truncated: expected " + std::to_string(imageBytes) + " bytes of samples after byte " +
                       std::to_string(dataStart) + ", the file ends after " +
                       std::to_string(fileBytes > dataStart ? fileBytes - dataStart : 0));
}

}  // namespace

void preflightVolumeFile(const std::string& path, size_t imageBytes) {
  const std::string l = lower(path);
  const size_t bytes = sizeOf(path);
  const std::string h = head(path, 65536);
  if (endsWith(l, ".nrrd") || endsWith(l, ".nhdr")) {
    if (h.rfind("NRRD", 0) != 0) return;  // ITK reports the bad magic itself
    const std::string enc = field(h, "\nencoding");
    if (enc != "raw") return;
    const std::string data = field(h, "\ndata file");
    if (!data.empty()) {
      if (data.find("LIST") == 0 || data.find('%') != std::string::npos) return;
      const std::string dpath = sibling(path, data);
      check(dpath, sizeOf(dpath), 0, imageBytes);
      return;
    }
    size_t end = h.find("\n\n");
    const size_t crlf = h.find("\r\n\r\n");
    if (crlf != std::string::npos && (end == std::string::npos || crlf < end)) end = crlf + 2;
    if (end == std::string::npos) return;
    check(path, bytes, end + 2, imageBytes);
  } else if (endsWith(l, ".mha") || endsWith(l, ".mhd")) {
    if (lower(field(h, "CompressedData")) == "true") return;
    const std::string data = field(h, "ElementDataFile");
    if (data.empty()) return;
    if (data == "LOCAL") {
      const size_t k = h.find("ElementDataFile");
      const size_t e = h.find('\n', k);
      if (e != std::string::npos) check(path, bytes, e + 1, imageBytes);
    } else if (data != "LIST" && data.find('%') == std::string::npos && data.find(' ') == std::string::npos) {
      const std::string dpath = sibling(path, data);
      check(dpath, sizeOf(dpath), 0, imageBytes);
    }
  } else if (endsWith(l, ".nii")) {
    if (h.size() < 348) throw InputError(path, "byte " + std::to_string(h.size()), "file is truncated: expected a 348-byte NIfTI header");
    int32_t sizeofHdr;
    std::memcpy(&sizeofHdr, h.data(), 4);
    const bool swap = sizeofHdr != 348;
    float offset;
    unsigned char b[4];
    std::memcpy(b, h.data() + 108, 4);
    if (swap) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
    std::memcpy(&offset, b, 4);
    if (offset >= 348 && offset < 1e9f) check(path, bytes, size_t(offset), imageBytes);
  } else if (endsWith(l, ".vtk")) {
    if (h.find("\nBINARY") == std::string::npos) return;
    const size_t k = h.find("LOOKUP_TABLE");
    if (k == std::string::npos) return;
    const size_t e = h.find('\n', k);
    if (e != std::string::npos) check(path, bytes, e + 1, imageBytes);
  }
}

}  // namespace kinvis
