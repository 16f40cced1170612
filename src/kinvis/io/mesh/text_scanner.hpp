#pragma once
// Whitespace-separated tokens of a text mesh file, with line numbers for error messages.
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace kinvis::meshio {

/// Reads tokens from bytes[start..]; line() is the 1-based line of the last token read.
class TextScanner {
 public:
  /// bytes: the whole file; start: byte offset to begin at, on line firstLine.
  TextScanner(const std::string& bytes, size_t start, int firstLine)
      : s_(bytes), pos_(start), line_(firstLine) {}

  /// Next token, or false at the end of the file. With sameLine, stops (false) at a newline.
  bool next(std::string_view& token, bool sameLine = false) {
    while (pos_ < s_.size() && isSpace(s_[pos_])) {
      if (s_[pos_] == '\n') {
        if (sameLine) return false;
        ++line_;
      }
      ++pos_;
    }
    if (pos_ < s_.size() && s_[pos_] == '#') {  // comment to the end of the line
      while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      return next(token, sameLine);
    }
    if (pos_ >= s_.size()) return false;
    const size_t begin = pos_;
    while (pos_ < s_.size() && !isSpace(s_[pos_])) ++pos_;
    token = std::string_view(s_).substr(begin, pos_ - begin);
    return true;
  }
  /// Skips the rest of the current line (to a '\n' or '\r').
  void skipLine() {
    while (pos_ < s_.size() && s_[pos_] != '\n' && s_[pos_] != '\r') ++pos_;
  }
  /// True when only whitespace is left.
  bool atEnd() const {
    for (size_t p = pos_; p < s_.size(); ++p)
      if (!isSpace(s_[p])) return false;
    return true;
  }
  /// Line of the last token (1-based).
  int line() const { return line_; }
  /// Byte offset just past the last token.
  size_t position() const { return pos_; }

  /// Whether token is a whole decimal number (a sign, digits, a point, an exponent).
  static bool isNumber(std::string_view token) {
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);
    double value = 0;
    auto [p, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && p == token.data() + token.size();
  }
  /// Parses token as a whole integer; false when it is not one.
  static bool toInt(std::string_view token, int64_t& value) {
    auto [p, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && p == token.data() + token.size();
  }

 private:
  static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
  const std::string& s_;
  size_t pos_;
  int line_;
};

/// The values of one line as assimp's text readers split them: at spaces and tabs only, into
/// `values` (cleared first; reused across lines).
inline void blankSeparated(std::string_view line, std::vector<std::string_view>& values) {
  values.clear();
  size_t pos = 0;
  while (pos < line.size()) {
    while (pos < line.size() && (line[pos] == ' ' || line[pos] == '\t')) ++pos;
    const size_t begin = pos;
    while (pos < line.size() && line[pos] != ' ' && line[pos] != '\t') ++pos;
    if (pos > begin) values.push_back(line.substr(begin, pos - begin));
  }
}

/// The same, as a new vector.
inline std::vector<std::string_view> blankSeparated(std::string_view line) {
  std::vector<std::string_view> values;
  blankSeparated(line, values);
  return values;
}

}  // namespace kinvis::meshio
