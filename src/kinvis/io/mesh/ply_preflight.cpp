#include "kinvis/io/mesh/preflight.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/text_scanner.hpp"

namespace kinvis::meshio {

namespace {

// Size in bytes of a PLY scalar type name, or 0 when unknown.
int plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" ||
      t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct PlyProperty {
  int countSize = 0;  // > 0 for a list: size of the count
  bool countSigned = false;
  int itemSize = 0;   // scalar size, or list item size
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads an unsigned list count of `size` bytes at p (file byte order `bigEndian`).
int64_t readCount(const unsigned char* p, int size, bool isSigned, bool bigEndian) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) {
    const int b = bigEndian ? i : size - 1 - i;
    v = (v << 8) | p[b];
  }
  if (isSigned && size < 8 && (v >> (8 * size - 1)) & 1) return -1;
  return int64_t(v);
}

// Walks the ASCII body token by token: every row must have its properties and list items.
void checkAsciiBody(const std::string& path, const std::string& bytes, size_t bodyStart,
                    int firstLine, const std::vector<PlyElement>& elements) {
  TextScanner scan(bytes, bodyStart, firstLine);
  std::string_view token;
  for (const PlyElement& e : elements)
    for (uint64_t row = 0; row < e.count; ++row)
      for (const PlyProperty& p : e.properties) {
        auto fail = [&](const std::string& what) {
          return InputError(path, "line " + std::to_string(scan.line()),
                            "ASCII PLY element '" + e.name + "' row " + std::to_string(row + 1) +
                                " of " + std::to_string(e.count) + ": " + what);
        };
        if (!scan.next(token)) throw fail("truncated: the file ends early");
        if (!p.countSize) continue;
        int64_t n = 0;
        if (!TextScanner::toInt(token, n) || n < 0)
          throw fail("list length '" + std::string(token) + "' is not a non-negative integer");
        for (int64_t k = 0; k < n; ++k)
          if (!scan.next(token)) throw fail("truncated: the file ends inside a list");
      }
}

}  // namespace

void checkPlyLength(const std::string& path, const std::string& bytes) {
  if (bytes.compare(0, 3, "ply") != 0)
    throw InputError(path, "byte 0", "not a PLY file; expected it to start with 'ply'");
  const size_t endTag = bytes.find("end_header");
  if (endTag == std::string::npos)
    throw InputError(path, "header", "PLY header has no end_header line");
  size_t bodyStart = bytes.find('\n', endTag);
  if (bodyStart == std::string::npos)
    throw InputError(path, "header", "PLY header is not terminated by a newline after end_header");
  ++bodyStart;

  std::istringstream header(bytes.substr(0, endTag));
  std::string line, format;
  std::vector<PlyElement> elements;
  int lineNo = 0;
  while (std::getline(header, line)) {
    ++lineNo;
    std::istringstream words(line);
    std::string word;
    words >> word;
    const std::string where = "header line " + std::to_string(lineNo);
    if (word == "format") {
      words >> format;
    } else if (word == "element") {
      PlyElement e;
      if (!(words >> e.name >> e.count))
        throw InputError(path, where, "expected 'element NAME COUNT'");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty())
        throw InputError(path, where, "property before any element");
      std::string type;
      words >> type;
      PlyProperty p;
      if (type == "list") {
        std::string countType, itemType;
        words >> countType >> itemType;
        p.countSize = plyTypeSize(countType);
        p.countSigned = countType[0] != 'u';
        p.itemSize = plyTypeSize(itemType);
        if (p.countSize == 0 || p.itemSize == 0)
          throw InputError(path, where, "unknown PLY list type '" + countType + " " + itemType + "'");
      } else {
        p.itemSize = plyTypeSize(type);
        if (p.itemSize == 0) throw InputError(path, where, "unknown PLY type '" + type + "'");
      }
      elements.back().properties.push_back(p);
    }
  }
  if (format == "ascii") return checkAsciiBody(path, bytes, bodyStart, lineNo + 2, elements);
  const bool bigEndian = format == "binary_big_endian";
  if (!bigEndian && format != "binary_little_endian")
    throw InputError(path, "header", "unknown PLY format '" + format +
                                         "'; expected ascii, binary_little_endian or binary_big_endian");

  const uint64_t size = bytes.size();
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  uint64_t pos = bodyStart;
  auto truncated = [&](const PlyElement& e, uint64_t row) {
    return InputError(path, "byte " + std::to_string(size),
                      "truncated binary PLY: element '" + e.name + "' row " + std::to_string(row + 1) +
                          " of " + std::to_string(e.count) + " ends past the end of the file (" +
                          std::to_string(size) + " bytes)");
  };
  for (const PlyElement& e : elements) {
    uint64_t fixed = 0;
    bool hasList = false;
    for (const PlyProperty& p : e.properties) {
      fixed += p.countSize ? p.countSize : p.itemSize;
      hasList = hasList || p.countSize;
    }
    // Quick reject before walking rows, so a huge declared count cannot make us loop for long.
    if (fixed > 0 && e.count > (size - pos) / fixed + 1) throw truncated(e, (size - pos) / fixed);
    if (!hasList) {
      if (pos + fixed * e.count > size) throw truncated(e, (size - pos) / std::max<uint64_t>(1, fixed));
      pos += fixed * e.count;
      continue;
    }
    for (uint64_t row = 0; row < e.count; ++row) {
      for (const PlyProperty& p : e.properties) {
        if (!p.countSize) {
          pos += p.itemSize;
          continue;
        }
        if (pos + p.countSize > size) throw truncated(e, row);
        const int64_t n = readCount(data + pos, p.countSize, p.countSigned, bigEndian);
        if (n < 0)
          throw InputError(path, "byte " + std::to_string(pos),
                           "negative list length in element '" + e.name + "'");
        pos += p.countSize + uint64_t(n) * p.itemSize;
        if (pos > size) throw truncated(e, row);
      }
      if (pos > size) throw truncated(e, row);
    }
  }
  if (pos > size) throw truncated(elements.back(), elements.back().count);
}

}  // namespace kinvis::meshio
