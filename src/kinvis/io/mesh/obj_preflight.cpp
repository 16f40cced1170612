// The lines of an OBJ file as assimp's OBJ reader takes them, checked before it reads them. The
// reader decides what a line is by its first character and counts a vertex's numbers by their
// first character, so several ways of writing a file that a user would call valid gave a wrong
// mesh without a word: a vertex line indented by a blank is skipped, a vertex of 5 numbers or one
// with ".5" among them is dropped (every later index then names the next vertex), and a face
// corner written "01" or "+1" is read as two corners. Each such line is refused here, by number.
#include <assimp/fast_atof.h>

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "kinvis/core/error.hpp"
#include "kinvis/io/mesh/preflight.hpp"
#include "kinvis/io/mesh/text_scanner.hpp"
#include "kinvis/io/quoted_text.hpp"

namespace kinvis::meshio {

namespace {

bool isLineEnd(char c) { return c == '\n' || c == '\r' || c == '\f' || c == '\0'; }

// The data lines of an OBJ as assimp reads them (IOStreamBuffer::getNextDataLine): a line ends
// at '\n', '\r', '\f' or NUL, and that one character is skipped. A '\\' just before a line end
// joins the next line: everything up to and including the next '\n' is skipped, and the character
// after it is taken whatever it is (a line end taken so ends what the reader sees of the line).
class ObjLines {
 public:
  explicit ObjLines(const std::string& bytes) : s_(bytes) {}

  /// The next line as the reader sees it (up to its first line end), or false at the end.
  bool next(std::string& text) {
    if (pos_ >= s_.size()) return false;
    text.clear();
    start_ = line_;
    bool seen = true;  // false once a line end was taken into the line: the reader stops there
    for (;;) {
      const char c = at(pos_);
      if (c == '\\' && isLineEnd(at(pos_ + 1))) {
        const size_t lf = s_.find('\n', pos_);
        advanceTo(lf == std::string::npos ? s_.size() : lf + 1);
      } else if (isLineEnd(c)) {
        break;
      }
      const char taken = at(pos_);
      if (isLineEnd(taken)) seen = false;
      if (seen) text += taken;
      advanceTo(pos_ + 1);
      if (pos_ >= s_.size()) break;
    }
    advanceTo(pos_ + 1);
    return true;
  }
  /// The line (counted by '\n', 1-based) the last line began on.
  int line() const { return start_; }

 private:
  // Past the end the reader's buffer holds '\n'.
  char at(size_t p) const { return p < s_.size() ? s_[p] : '\n'; }
  void advanceTo(size_t pos) {
    pos = std::min(pos, s_.size());
    line_ += int(std::count(s_.begin() + long(pos_), s_.begin() + long(pos), '\n'));
    pos_ = pos;
  }
  const std::string& s_;
  size_t pos_ = 0;
  int line_ = 1, start_ = 1;
};

/// What assimp's number parser throws (its own exception type is not exported).
struct NumberError : std::runtime_error {
  template <class... Args>
  explicit NumberError(Args&&...) : std::runtime_error("not a number") {}
};

// The longest word the reader copies whole (its buffer is 4096 characters with the NUL; a longer
// word is read as two).
constexpr size_t kMaxWord = 4094;

// Whether the reader counts word as a number: it looks at the first character only.
bool countedAsNumber(std::string_view word) {
  const char c = word[0];
  if ((c >= '0' && c <= '9') || c == '-' || c == '+') return true;
  auto startsWith = [&](const char* name) {
    if (word.size() < 3) return false;
    for (int i = 0; i < 3; ++i)
      if ((word[size_t(i)] | 0x20) != name[i]) return false;
    return true;
  };
  return startsWith("nan") || startsWith("inf");
}

std::string lineName(int line) { return "line " + std::to_string(line); }

// The numbers of a `v` or `vt` line (words[1...]): the words before a comment, each a whole
// number, and as many as the reader counts. Returns how many.
size_t checkNumbers(const std::string& path, int line, const std::vector<std::string_view>& words, const char* what) {
  size_t values = 0, counted = 0;
  bool comment = false;
  for (size_t k = 1; k < words.size(); ++k) {
    const std::string_view w = words[k];
    if (w[0] == '#') comment = true;
    counted += countedAsNumber(w);
    if (comment) continue;
    // The reader's number ends at a '#' that follows it without a blank ("3#c" is 3); the rest of
    // the line is a comment.
    const std::string_view value = w.substr(0, w.find('#'));
    comment = value.size() < w.size();
    if (!TextScanner::isNumber(value)) {
      double v = 0;
      const auto [end, ec] = std::from_chars(value.data() + (value[0] == '+'), value.data() + value.size(), v);
      if (ec == std::errc::result_out_of_range && end == value.data() + value.size())
        throw InputError(path, lineName(line), "'" + io::printable(w) + "' is beyond any float; expected finite numbers");
      throw InputError(path, lineName(line), "'" + io::printable(w) + "' is not a number; expected " + what);
    }
    if (w.size() > kMaxWord)
      throw InputError(path, lineName(line), "a number of " + std::to_string(w.size()) +
                                                 " characters; expected at most " + std::to_string(kMaxWord));
    if (!countedAsNumber(w))
      throw InputError(path, lineName(line),
                       "'" + io::printable(w) + "': kinvis's OBJ reader does not count a number that begins with '" +
                           std::string(1, w[0]) + "'; expected a digit first (0" + io::printable(w) + ")");
    ++values;
  }
  if (counted != values)
    throw InputError(path, lineName(line), "numbers in the comment after " + std::string(what) +
                                               ": kinvis's OBJ reader counts them with the line's own; expected a "
                                               "comment without numbers, or on a line of its own");
  return values;
}

float number(std::string_view word) {
  const std::string text(word);
  float v = 0;
  Assimp::fast_atoreal_move<float, NumberError>(text.c_str(), v);
  return v;
}

// One corner of a face: v, v/vt, v//vn or v/vt/vn, each index a whole number from 1 (or from -1,
// counting back from the last vertex so far), written without a sign or leading zero: the reader
// takes an index's length from its value's digits. Returns the vertex index as written.
int64_t cornerVertex(const std::string& path, int line, std::string_view corner) {
  auto bad = [&](const std::string& why) {
    if (corner[0] == '#')
      return InputError(path, lineName(line),
                        "a comment after a face's corners: kinvis's OBJ reader reads it as an index; "
                        "expected the comment on a line of its own");
    return InputError(path, lineName(line), "'" + io::printable(corner) + "' is not a face corner (" + why +
                                                "); expected v, v/vt, v//vn or v/vt/vn, indices from 1 or from -1 back");
  };
  int64_t vertex = 0;
  size_t part = 0, begin = 0;
  for (size_t p = 0; p <= corner.size(); ++p) {
    if (p < corner.size() && corner[p] != '/') continue;
    const std::string_view index = corner.substr(begin, p - begin);
    if (part > 2) throw bad("more than three indices");
    if (index.empty()) {
      if (part != 1 || p == corner.size()) throw bad("an index is missing");  // only v//vn leaves one out
    } else {
      const size_t sign = index[0] == '-' ? 1 : 0;
      int64_t value = 0;
      if (index.size() == sign || index.size() > sign + 18 || !TextScanner::toInt(index, value))
        throw bad("an index is not a whole number");
      if (index[sign] == '0') throw bad("an index is 0 or begins with 0");
      if (part == 0) vertex = value;
    }
    ++part, begin = p + 1;
  }
  return vertex;
}

std::vector<Vec3f> walkObj(const std::string& path, const std::string& bytes) {
  ObjLines lines(bytes);
  std::string text;
  std::vector<std::string_view> words;
  std::vector<Vec3f> positions;
  int64_t highest = 0;  // the highest positive vertex index: checked against the final count
  int highestLine = 0;
  bool insideCurves = false;  // a cstype section, which the reader skips to its "end"
  while (lines.next(text)) {
    if (text.empty()) continue;
    const int line = lines.line();
    blankSeparated(text, words);
    const std::string_view first = words.empty() ? std::string_view() : words[0];
    if (insideCurves) {
      insideCurves = !(text[0] == 'e' && first == "end");
      continue;
    }
    switch (text[0]) {
      case 'v':
        if (text.size() > 1 && (text[1] == ' ' || text[1] == '\t')) {
          const size_t n = checkNumbers(path, line, words, "a vertex's x y z");
          if (n != 3 && n != 4 && n != 6)
            throw InputError(path, lineName(line), "a vertex of " + std::to_string(n) +
                                                       " numbers; expected x y z, x y z w or x y z r g b");
          const Vec3f p(number(words[1]), number(words[2]), number(words[3]));
          if (n == 4) {
            const float w = number(words[4]);
            if (w == 0) throw InputError(path, lineName(line), "w is 0; expected x y z w with w other than 0");
            positions.push_back(p / w);
          } else {
            positions.push_back(p);
          }
        } else if (first == "vt") {
          const size_t n = checkNumbers(path, line, words, "a texture coordinate's u v");
          if (n != 2 && n != 3)
            throw InputError(path, lineName(line), "a texture coordinate of " + std::to_string(n) +
                                                       " numbers; expected u v or u v w");
        }
        break;
      case 'f':
      case 'l':
      case 'p':
        for (size_t k = 1; k < words.size(); ++k) {
          const int64_t v = cornerVertex(path, line, words[k]);
          if (v < 0 && -v > int64_t(positions.size()))
            throw InputError(path, lineName(line), "vertex index " + std::to_string(v) +
                                                       " reaches before the first vertex: " +
                                                       std::to_string(positions.size()) + " vertices precede this line");
          if (v > highest) highest = v, highestLine = line;
        }
        break;
      case 'c':
        insideCurves = first == "cstype";
        break;
      case ' ':
      case '\t':
        // The reader skips a line that begins with a blank: a vertex or face there would be lost.
        if (first == "v" || first == "vt" || first == "vn" || first == "f" || first == "l" || first == "p")
          throw InputError(path, lineName(line), "a '" + std::string(first) +
                                                     "' line that begins with a blank, which kinvis's OBJ reader "
                                                     "skips; expected the keyword at the start of the line");
        break;
      default:
        break;
    }
  }
  if (highest > int64_t(positions.size()))
    throw InputError(path, lineName(highestLine), "vertex index " + std::to_string(highest) +
                                                      " out of range; the file has " + std::to_string(positions.size()) +
                                                      " vertices");
  return positions;
}

}  // namespace

std::vector<Vec3f> readObjVertices(const std::string& path, const std::string& bytes) { return walkObj(path, bytes); }

}  // namespace kinvis::meshio
