#include "kinvis/io/mesh/preflight.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <string>
#include <string_view>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/text_scanner.hpp"
#include "kinvis/io/quoted_text.hpp"

namespace kinvis::meshio {

bool isAsciiStl(const std::string& bytes) {
  if (bytes.compare(0, 5, "solid") != 0) return false;
  // Binary files may also begin with "solid" in their 80-byte comment: ASCII ones have text
  // facets and no control bytes in the first few hundred bytes.
  const size_t n = std::min<size_t>(bytes.size(), 512);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = bytes[i];
    if (c < 9 || (c > 13 && c < 32) || c > 126) return false;
  }
  return bytes.find("facet", 5) != std::string::npos || bytes.find("endsolid") != std::string::npos;
}

namespace {
// A coordinate as assimp's number parser reads it: a decimal number, whose point may be a comma.
bool isStlNumber(std::string_view token) {
  std::string text(token);
  if (const size_t comma = text.find(','); comma != std::string::npos) text[comma] = '.';
  return TextScanner::isNumber(text);
}

// ASCII STL: every facet has three vertices and an endfacet, and the solid ends with endsolid
// (assimp silently keeps the complete facets of a cut file).
void checkAsciiStl(const std::string& path, const std::string& bytes) {
  TextScanner scan(bytes, 0, 1);
  std::string_view token;
  int64_t facets = 0, vertices = 0;
  bool inFacet = false, ended = false;
  auto fail = [&](const std::string& what) {
    return InputError(path, "line " + std::to_string(scan.line()), "ASCII STL: " + what);
  };
  while (scan.next(token)) {
    if (token == "facet") {
      if (inFacet) throw fail("facet inside a facet; expected endfacet");
      inFacet = true, ended = false, vertices = 0, ++facets;
    } else if (token == "vertex") {
      if (!inFacet) throw fail("vertex outside a facet");
      ++vertices;
      // assimp's own message for a missing coordinate quotes the rest of the file.
      for (int k = 0; k < 3; ++k) {
        if (!scan.next(token, true))
          throw fail("vertex " + std::to_string(vertices) + " of facet " + std::to_string(facets) + " has " +
                     std::to_string(k) + " coordinates; expected 3 numbers");
        if (!isStlNumber(token))
          throw fail("vertex " + std::to_string(vertices) + " of facet " + std::to_string(facets) + ": '" +
                     io::printable(token) + "' is not a number; expected 3 numbers");
      }
    } else if (token == "endfacet") {
      if (!inFacet || vertices != 3)
        throw fail("facet " + std::to_string(facets) + " has " + std::to_string(vertices) +
                   " vertices; expected 3");
      inFacet = false;
    } else if (token == "endsolid") {
      if (inFacet) throw fail("endsolid inside a facet");
      ended = true;
      scan.skipLine();  // the solid's name
    } else if (token == "solid") {
      ended = false;
      scan.skipLine();
    }
  }
  if (inFacet || !ended)
    throw fail("truncated: the file ends " + std::string(inFacet ? "inside a facet" : "before endsolid"));
}
}  // namespace

void checkStlLength(const std::string& path, const std::string& bytes) {
  if (isAsciiStl(bytes)) return checkAsciiStl(path, bytes);
  if (bytes.size() < 84)
    throw InputError(path, "byte " + std::to_string(bytes.size()),
                     "truncated binary STL: expected at least an 84-byte header");
  uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | uint8_t(bytes[80 + i]);
  const uint64_t need = 84 + 50 * uint64_t(n);
  if (bytes.size() < need) {
    // assimp reads keywords in lower case only: an upper-case ASCII file is taken for binary.
    if (bytes.size() >= 5 && bytes.compare(0, 5, "solid") != 0 &&
        std::equal(bytes.begin(), bytes.begin() + 5, "SOLID",
                   [](char a, char b) { return std::toupper(static_cast<unsigned char>(a)) == b; }))
      throw InputError(path, "line 1", "ASCII STL with keywords not in lower case ('" + io::printable(bytes.substr(0, 5)) +
                                           "'); kinvis's STL reader takes solid, facet, vertex... in lower case only");
    throw InputError(path, "byte " + std::to_string(bytes.size()),
                     "truncated binary STL: header declares " + std::to_string(n) +
                         " triangles, expected " + std::to_string(need) + " bytes");
  }
  // assimp takes a file for binary STL only at exactly that length, and refused a longer one as
  // neither binary nor ASCII.
  if (bytes.size() > need)
    throw InputError(path, "byte " + std::to_string(need),
                     "binary STL of " + std::to_string(bytes.size()) + " bytes: its header declares " + std::to_string(n) +
                         " triangles, which end at byte " + std::to_string(need) + "; expected no bytes after them");
}

}  // namespace kinvis::meshio
