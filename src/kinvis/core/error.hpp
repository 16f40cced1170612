#pragma once
// The one exception type for problems with user input (STYLE.md point 6). The command line turns it
// into a single line on stderr and exit code 2.
#include <stdexcept>
#include <string>

namespace kinvis {

/// Bad user input: which file (or option), where in it, and what was expected.
class InputError : public std::runtime_error {
 public:
  /// source: a file path or an option name; where: line, byte or field (may be empty).
  InputError(std::string source, std::string where, const std::string& what)
      : std::runtime_error(format(source, where, what)), source_(std::move(source)),
        where_(std::move(where)) {}

  /// The file or option the problem is in.
  const std::string& source() const { return source_; }
  /// Position inside the source ("line 12", "byte 4096"), or empty.
  const std::string& where() const { return where_; }

 private:
  static std::string format(const std::string& source, const std::string& where,
                            const std::string& what) {
    std::string s = source;
    if (!where.empty()) s += ":" + where;
    if (!s.empty()) s += ": ";
    return s + what;
  }
  std::string source_, where_;
};

/// Internal invariant check that stays on in release builds; throws std::logic_error.
#define KINVIS_CHECK(cond, msg)                                                          \
  do {                                                                                   \
    if (!(cond))                                                                         \
      throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) +    \
                             ": internal check failed: " #cond ": " + std::string(msg)); \
  } while (0)

}  // namespace kinvis
