// OFF checks before assimp. Its OFF reader accepts out-of-range face indices and short files
// silently, and reads the body line by line in a way of its own, which drops faces without a
// word; so counts, lines and indices are checked here.
#include <algorithm>
#include <string_view>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/preflight.hpp"
#include "kinvis/io/mesh/text_scanner.hpp"

namespace kinvis::meshio {

namespace {

// The body lines of an OFF file as assimp's OFF reader takes them (ParsingUtils' GetNextLine into
// a 4,096-byte buffer): a line ends at '\n', '\r', '\f' or NUL, and the line ends after it are
// skipped, so empty lines vanish; a line of blanks or a comment is a line like any other.
class OffLines {
 public:
  /// The most characters of a line assimp's buffer holds; a longer line is read as two (and the
  /// buffer's terminating NUL goes one byte past it).
  static constexpr size_t kMaxLine = 4095;

  /// start: just past the edge count; skips what assimp skips before the first vertex (blanks,
  /// line ends, and lines that begin with '#').
  OffLines(const std::string& bytes, size_t start, int line) : s_(bytes), pos_(start), line_(line) {
    for (;;) {
      while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\r' || s_[pos_] == '\n'))
        advance();
      if (pos_ >= s_.size() || s_[pos_] != '#') break;
      while (pos_ < s_.size() && !isLineEnd(s_[pos_])) advance();
    }
  }

  /// The next line, or false at the end of the file (or at a NUL, where assimp stops).
  bool next(std::string_view& text) {
    if (pos_ >= s_.size() || s_[pos_] == '\0') return false;
    size_t end = pos_;
    while (end < s_.size() && !isLineEnd(s_[end])) ++end;
    text = std::string_view(s_).substr(pos_, end - pos_);
    start_ = line_;
    pos_ = end;
    while (pos_ < s_.size() && isLineEnd(s_[pos_]) && s_[pos_] != '\0') advance();
    return true;
  }
  /// The line (counted by '\n', 1-based) the last line began on.
  int line() const { return start_; }

 private:
  static bool isLineEnd(char c) { return c == '\n' || c == '\r' || c == '\f' || c == '\0'; }
  void advance() { line_ += s_[pos_++] == '\n'; }
  const std::string& s_;
  size_t pos_;
  int line_, start_ = 0;
};

}  // namespace

int64_t checkOff(const std::string& path, const std::string& bytes) {
  TextScanner scan(bytes, 0, 1);
  std::string_view token;
  auto fail = [&](int line, const std::string& what) {
    return InputError(path, "line " + std::to_string(line), what);
  };
  if (!scan.next(token) || token.size() < 3 || token.substr(token.size() - 3) != "OFF")
    throw fail(scan.line(), "not an OFF file; expected it to start with OFF");
  const int dims = token.find('4') != std::string_view::npos ? 4 : 3;
  int64_t counts[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    // One line: assimp takes the edge count from the next word wherever it is, so "8 6" took the
    // first vertex's x for it and read every vertex shifted by one number.
    const int countsLine = scan.line();
    if (!scan.next(token, k > 0)) {
      if (k > 0 && !scan.atEnd())
        throw fail(countsLine, "the counts line holds " + std::to_string(k) +
                                   " numbers; expected vertex, face and edge counts on one line (the edges may be 0)");
      throw fail(scan.line(), "truncated: expected vertex, face and edge counts");
    }
    if (k == 0 && token == "BINARY") throw fail(scan.line(), "binary OFF is not supported; expected ASCII OFF");
    if (!TextScanner::toInt(token, counts[k]) || counts[k] < 0)
      throw fail(scan.line(), "count '" + std::string(token) + "' is not a non-negative integer");
  }
  const int64_t nv = counts[0], nf = counts[1];
  OffLines lines(bytes, scan.position(), scan.line());
  std::string_view line;
  auto nextLine = [&](const std::string& what, int64_t index, int64_t count) {
    if (!lines.next(line))
      throw fail(lines.line() + 1, "truncated: expected " + std::to_string(count) + " " + what + "s, found " +
                                       std::to_string(index));
    if (line.size() > OffLines::kMaxLine)
      throw fail(lines.line(), what + " " + std::to_string(index) + ": a line of " + std::to_string(line.size()) +
                                   " characters; expected at most " + std::to_string(OffLines::kMaxLine));
    const std::vector<std::string_view> values = blankSeparated(line);
    if (values.empty() || values[0][0] == '#')
      throw fail(lines.line(), "a blank line or comment where " + what + " " + std::to_string(index) +
                                   " should be (each is one line)");
    return values;
  };
  for (int64_t v = 0; v < nv; ++v)
    if (nextLine("vertex", v, nv).size() < size_t(dims))  // then optional colour or normal
      throw fail(lines.line(), "vertex " + std::to_string(v) + " has fewer than " + std::to_string(dims) +
                                   " coordinates");
  for (int64_t f = 0; f < nf; ++f) {
    const std::vector<std::string_view> values = nextLine("face", f, nf);
    int64_t n = 0;
    if (!TextScanner::toInt(values[0], n) || n < 0)
      throw fail(lines.line(), "face " + std::to_string(f) + ": corner count '" + std::string(values[0]) +
                                   "' is not a non-negative integer");
    // assimp drops a face of more corners without a word (a hole in the surface).
    if (n > 9)
      throw fail(lines.line(), "face " + std::to_string(f) + " has " + std::to_string(n) +
                                   " corners; the OFF reader takes at most 9 (split the face)");
    if (values.size() < size_t(n) + 1)
      throw fail(lines.line(), "face " + std::to_string(f) + " has fewer than " + std::to_string(n) + " indices");
    for (int64_t k = 1; k <= n; ++k) {  // then an optional colour
      int64_t i = 0;
      if (!TextScanner::toInt(values[size_t(k)], i) || i < 0 || i >= nv)
        throw fail(lines.line(), "face " + std::to_string(f) + ": vertex index '" + std::string(values[size_t(k)]) +
                                     "' out of range; expected 0.." + std::to_string(nv - 1));
    }
  }
  return nv;
}

}  // namespace kinvis::meshio
