#include "kinvis/io/mesh/preflight.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/text_scanner.hpp"
#include "kinvis/io/quoted_text.hpp"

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

bool isIntegerType(const std::string& t) {
  return plyTypeSize(t) > 0 && t != "float" && t != "float32" && t != "double" && t != "float64";
}

struct PlyProperty {
  std::string name;
  int countSize = 0;  // > 0 for a list: size of the count
  bool countSigned = false;
  int itemSize = 0;   // scalar size, or list item size
  bool itemInteger = false;  // the scalar or the list items are of an integer type
  bool itemSigned = false;   // ... of a signed one
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads an unsigned integer of `size` bytes at p (file byte order `bigEndian`): a list count or
// index; -1 for a negative one of a signed type.
int64_t readCount(const unsigned char* p, int size, bool isSigned, bool bigEndian) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) {
    const int b = bigEndian ? i : size - 1 - i;
    v = (v << 8) | p[b];
  }
  if (isSigned && size < 8 && (v >> (8 * size - 1)) & 1) return -1;
  return int64_t(v);
}

// The lines of an ASCII PLY body as assimp reads them (IOStreamBuffer::getNextLine): a line ends
// at '\n', '\r', '\f' or NUL, and when a line would begin on one of those, everything up to and
// including the next '\n' is skipped first. So "\r\n" ends one line and a lone "\r" does too,
// one empty line vanishes, but a second one (or a line of blanks) is a row with no values: the
// faces after it no longer match their count and an ai_assert in assimp's TriangulateProcess
// aborted the program (fuzz_mesh_ply). Values on a line are separated by spaces and tabs.
class AssimpLines {
 public:
  /// start: the byte after the end_header line's first line-end character, on line `line`.
  AssimpLines(const std::string& bytes, size_t start, int line) : s_(bytes), pos_(start), line_(line) {}

  /// The next line (without its end), or false at the end of the file.
  bool next(std::string_view& text) {
    if (pos_ < s_.size() && isLineEnd(s_[pos_])) {
      const size_t lf = s_.find('\n', pos_);
      advanceTo(lf == std::string::npos ? s_.size() : lf + 1);
    }
    if (pos_ >= s_.size()) return false;
    size_t end = pos_;
    while (end < s_.size() && !isLineEnd(s_[end])) ++end;
    text = std::string_view(s_).substr(pos_, end - pos_);
    start_ = line_;
    unended_ = end == s_.size();
    advanceTo(std::min(end + 1, s_.size()));
    return true;
  }
  /// The line (counted by '\n', 1-based) the last line began on.
  int line() const { return start_; }
  /// Whether the last line ran to the end of the file, with no line end.
  bool unended() const { return unended_; }

 private:
  static bool isLineEnd(char c) { return c == '\n' || c == '\r' || c == '\f' || c == '\0'; }
  void advanceTo(size_t pos) {
    line_ += int(std::count(s_.begin() + long(pos_), s_.begin() + long(pos), '\n'));
    pos_ = pos;
  }
  const std::string& s_;
  size_t pos_;
  int line_, start_ = 0;
  bool unended_ = false;
};

// Walks the ASCII body: each row one line as assimp splits them, with exactly its properties and
// list items.
void checkAsciiBody(const std::string& path, const std::string& bytes, size_t bodyStart, int firstLine, const std::vector<PlyElement>& elements) {
  // assimp reads each line as a C string: a NUL ends it there, the rest of the line becomes the
  // next row, and the faces that follow no longer match what was counted (fuzz_mesh_ply: an
  // ai_assert in TriangulateProcess aborted, the release program too).
  if (const size_t nul = bytes.find('\0', bodyStart); nul != std::string::npos)
    throw InputError(path, "line " + std::to_string(firstLine + std::count(bytes.begin() + long(bodyStart), bytes.begin() + long(nul), '\n')),
                     "ASCII PLY holds a NUL byte: expected text");
  AssimpLines lines(bytes, bodyStart, firstLine);
  std::string_view line;
  int64_t vertices = 0;
  for (const PlyElement& e : elements)
    if (e.name == "vertex") vertices = int64_t(e.count);
  for (const PlyElement& e : elements)
    for (uint64_t row = 0; row < e.count; ++row) {
      if (!lines.next(line))
        throw InputError(path, "line " + std::to_string(lines.line() + 1),
                         "ASCII PLY element '" + e.name + "' row " + std::to_string(row + 1) + " of " +
                             std::to_string(e.count) + ": truncated: the file ends early");
      auto fail = [&](const std::string& what) {
        return InputError(path, "line " + std::to_string(lines.line()),
                          "ASCII PLY element '" + e.name + "' row " + std::to_string(row + 1) +
                              " of " + std::to_string(e.count) + ": " + what);
      };
      auto tooFew = [&] {
        return lines.unended() ? "truncated: the file ends inside the row" : "too few values on the line";
      };
      const std::vector<std::string_view> values = blankSeparated(line);
      if (values.empty() && !e.properties.empty())
        throw fail("a blank line where the row should be (each row is one line)");
      size_t next = 0;
      auto take = [&]() {
        if (next == values.size()) throw fail(tooFew());
        return values[next++];
      };
      // assimp reads what it can of an integer value: a face index "3.7" was 3.
      auto integer = [&](std::string_view value, const PlyProperty& p) {
        int64_t v = 0;
        if (!value.empty() && value[0] == '+') value.remove_prefix(1);
        if (!TextScanner::toInt(value, v))
          throw fail("property '" + io::printable(p.name) + "': '" + io::printable(value) +
                     "' is not a whole number; expected integers for its integer type");
        return v;
      };
      const bool faceCorners = e.name == "face";
      for (const PlyProperty& p : e.properties) {
        const std::string_view value = take();
        if (!p.countSize) {
          if (p.itemInteger) integer(value, p);
          continue;
        }
        int64_t n = 0;
        if (!TextScanner::toInt(value, n) || n < 0)
          throw fail("list length '" + std::string(value) + "' is not a non-negative integer");
        if (n == 0 && e.name == "face") throw fail("face with no vertices");
        if (uint64_t(n) > values.size() - next) throw fail(tooFew());
        if (p.itemInteger)
          for (size_t k = next; k < next + size_t(n); ++k) {
            const int64_t v = integer(values[k], p);
            if (faceCorners && (p.name == "vertex_indices" || p.name == "vertex_index") && (v < 0 || v >= vertices))
              throw fail("vertex index " + std::to_string(v) + " out of range; expected 0.." + std::to_string(vertices - 1));
          }
        next += size_t(n);
      }
      if (next < values.size())
        throw fail("unexpected value '" + std::string(values[next]) + "' after the row's properties");
    }
}

}  // namespace

PlyHeader checkPlyLength(const std::string& path, const std::string& bytes) {
  if (bytes.compare(0, 3, "ply") != 0)
    throw InputError(path, "byte 0", "not a PLY file; expected it to start with 'ply'");
  // The header is the lines up to one that is exactly "end_header" (a substring is not enough:
  // assimp loops forever on a header without that line).
  std::string line, format;
  std::vector<PlyElement> elements;
  int lineNo = 0;
  size_t bodyStart = std::string::npos, textStart = 0;  // binary rows, and ASCII lines as assimp reads them
  int textLine = 0;
  for (size_t pos = 0; pos < bytes.size() && bodyStart == std::string::npos;) {
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos)
      throw InputError(path, "header line " + std::to_string(lineNo + 1),
                       "PLY header has no end_header line");
    line = bytes.substr(pos, eol - pos);
    ++lineNo;
    // assimp ends a line at '\r', '\f' or NUL as well as '\n': only "\r\n" is read alike by both.
    for (size_t i = 0; i < line.size(); ++i)
      if (line[i] == '\f' || line[i] == '\0' || (line[i] == '\r' && i + 1 != line.size()))
        throw InputError(path, "header line " + std::to_string(lineNo),
                         line[i] == '\0' ? "NUL byte in the PLY header; expected text"
                                         : "a carriage return or form feed inside a PLY header line; expected one line per keyword");
    // The body starts just past the line's first end character, where assimp goes on reading.
    const size_t next = !line.empty() && line.back() == '\r' ? eol : eol + 1;
    pos = eol + 1;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
      line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    const std::string where = "header line " + std::to_string(lineNo);
    if (word == "end_header") {
      if (line != "end_header") throw InputError(path, where, "expected 'end_header' alone on its line");
      bodyStart = pos;
      textStart = next;
      textLine = next == eol ? lineNo : lineNo + 1;
    } else if (word == "format") {
      // Once, before the elements: a second format line made the check read the body as binary
      // where assimp read it as ASCII, and assimp crashed (fuzz_mesh_ply).
      if (!format.empty()) throw InputError(path, where, "a second format line; expected one");
      if (!elements.empty()) throw InputError(path, where, "format after an element; expected it first");
      std::string version, rest;
      if (!(words >> format >> version) || version != "1.0" || (words >> rest))
        throw InputError(path, where, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
    } else if (word == "element") {
      PlyElement e;
      std::string count, rest;
      int64_t n = 0;
      // The count a whole number and the last word: "99999999ply" is not 99999999.
      if (!(words >> e.name >> count) || (words >> rest) || !TextScanner::toInt(count, n) || n < 0)
        throw InputError(path, where, "expected 'element NAME COUNT'");
      // A name is a word: assimp read the count of `22222222222222222222face 4` from the digits
      // of the name and allocated 43 GB (fuzz_mesh_ply).
      if (!std::isalpha(static_cast<unsigned char>(e.name[0])) && e.name[0] != '_')
        throw InputError(path, where, "element name '" + io::printable(e.name) + "' does not start with a letter");
      e.count = uint64_t(n);
      for (const PlyElement& other : elements)
        if (other.name == e.name) throw InputError(path, where, "element '" + io::printable(e.name) + "' declared twice");
      if (!elements.empty() && elements.back().properties.empty())
        throw InputError(path, where, "element '" + io::printable(elements.back().name) + "' has no properties");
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
        p.itemInteger = isIntegerType(itemType);
        p.itemSigned = itemType[0] != 'u';
        if (p.countSize == 0 || p.itemSize == 0)
          throw InputError(path, where, "unknown PLY list type '" + countType + " " + itemType + "'");
      } else {
        p.itemSize = plyTypeSize(type);
        p.itemInteger = isIntegerType(type);
        if (p.itemSize == 0) throw InputError(path, where, "unknown PLY type '" + io::printable(type) + "'");
      }
      std::string name, rest;
      if (!(words >> name) || (words >> rest))
        throw InputError(path, where, "expected 'property TYPE NAME' or 'property list COUNT ITEM NAME'");
      if (!std::isalpha(static_cast<unsigned char>(name[0])) && name[0] != '_')
        throw InputError(path, where, "property name '" + io::printable(name) + "' does not start with a letter");
      p.name = name;
      elements.back().properties.push_back(p);
    } else if (word != "ply" && word != "comment" && word != "obj_info" && !word.empty()) {
      throw InputError(path, where, "unknown PLY header keyword '" + word + "'");
    }
  }
  if (bodyStart == std::string::npos)
    throw InputError(path, "header", "PLY header has no end_header line");
  if (!elements.empty() && elements.back().properties.empty())
    throw InputError(path, "header", "element '" + io::printable(elements.back().name) + "' has no properties");
  // assimp reads a missing coordinate as 0: a vertex element without z loaded a flattened shape.
  for (const PlyElement& e : elements) {
    if (e.name != "vertex" || e.count == 0) continue;
    for (const char* axis : {"x", "y", "z"}) {
      const bool has = std::any_of(e.properties.begin(), e.properties.end(),
                                   [&](const PlyProperty& p) { return p.name == axis && !p.countSize; });
      if (!has)
        throw InputError(path, "header", std::string("element 'vertex' has no property '") + axis + "'; expected x, y and z");
    }
  }
  const auto vertex = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
  const int64_t vertices = vertex == elements.end() ? 0 : int64_t(vertex->count);
  PlyHeader header{vertices, format != "ascii", bodyStart};
  if (!header.binary) {
    checkAsciiBody(path, bytes, textStart, textLine, elements);
    return header;
  }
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
        if (n == 0 && e.name == "face")  // assimp aborts on an empty face
          throw InputError(path, "byte " + std::to_string(pos), "face " + std::to_string(row + 1) +
                                                                    " has no vertices");
        const uint64_t items = pos + p.countSize;
        pos = items + uint64_t(n) * p.itemSize;
        if (pos > size) throw truncated(e, row);
        // assimp's validation said only "aiMesh::mFaces[1]::mIndices[2] is out of range".
        if (e.name == "face" && p.itemInteger && (p.name == "vertex_indices" || p.name == "vertex_index"))
          for (int64_t k = 0; k < n; ++k) {
            const uint64_t at = items + uint64_t(k) * p.itemSize;
            const int64_t v = readCount(data + at, p.itemSize, p.itemSigned, bigEndian);
            if (v < 0 || v >= vertices)
              throw InputError(path, "byte " + std::to_string(at),
                               "face " + std::to_string(row + 1) + " of " + std::to_string(e.count) + ": vertex index " +
                                   (v < 0 ? std::string("below 0") : std::to_string(v)) + " out of range; expected 0.." +
                                   std::to_string(vertices - 1));
          }
      }
      if (pos > size) throw truncated(e, row);
    }
  }
  if (pos > size) throw truncated(elements.back(), elements.back().count);
  return header;
}

std::optional<std::string> plyAsAssimpReadsIt(const std::string& bytes, const PlyHeader& header) {
  const size_t lineEnd = header.bodyStart - 1;  // the end_header line's '\n'
  if (!header.binary || header.bodyStart >= bytes.size() || bytes[header.bodyStart] != '\n' ||
      (lineEnd > 0 && bytes[lineEnd - 1] == '\r'))
    return std::nullopt;
  std::string patched = bytes;
  patched.insert(lineEnd, 1, '\r');
  return patched;
}

}  // namespace kinvis::meshio
