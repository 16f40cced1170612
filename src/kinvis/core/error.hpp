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
  InputError(std::string source, std::string where, std::string what)
      : InputError(OneLine{}, oneLine(std::move(source)), oneLine(std::move(where)), oneLine(std::move(what))) {}

  /// The file or option the problem is in.
  const std::string& source() const { return source_; }
  /// Position inside the source ("line 12", "byte 4096"), or empty.
  const std::string& where() const { return where_; }
  /// What was wrong, without the source and position.
  const std::string& detail() const { return detail_; }
  /// The one-line message with `source` in place of source() (a front end's own spelling).
  std::string message(const std::string& source) const { return format(source, where_, detail_); }

 private:
  struct OneLine {};  // the parts are already one line each
  InputError(OneLine, std::string source, std::string where, std::string what)
      : std::runtime_error(format(source, where, what)), source_(std::move(source)), where_(std::move(where)),
        detail_(std::move(what)) {}
  static std::string format(const std::string& source, const std::string& where,
                            const std::string& what) {
    std::string s = source;
    if (!where.empty()) s += ":" + where;
    if (!s.empty()) s += ": ";
    return s + what;
  }
  /// `text` with every control byte (a line end, a tab, a NUL) shown as '?': what a message
  /// quotes from a file (a binary file's bytes, a word with a NUL in it) leaves it one line of
  /// text, whole when printed as a C string. Other bytes stay (UTF-8 names of files).
  static std::string oneLine(std::string text) {
    for (char& c : text)
      if (static_cast<unsigned char>(c) < 32 || c == 127) c = '?';
    return text;
  }
  std::string source_, where_, detail_;
};

/// Bad value of one of the library's own parameters, named as the public API names it
/// ("particles", "max_memory", "camera"; docs/api.md). Each front end shows it in its own
/// spelling (the command line: --max-memory; Python: max_memory=) with message().
class ParameterError : public InputError {
 public:
  ParameterError(std::string parameter, std::string where, std::string what)
      : InputError(std::move(parameter), std::move(where), std::move(what)) {}
  /// The parameter's API name (snake_case).
  const std::string& parameter() const { return source(); }
};

/// The command line's spelling of an API parameter name: max_memory -> --max-memory; a rule
/// parameter pcd.k -> --set pcd.k. Anything that is not a name (a file and line a caller put
/// in its place) stays as it is.
inline std::string commandLineSpelling(const std::string& parameter) {
  for (char c : parameter)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.')) return parameter;
  if (parameter.find('.') != std::string::npos) return "--set " + parameter;
  std::string s = "--" + parameter;
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

/// The one line the command line prints for an input error: parameters in --option spelling.
inline std::string commandLineMessage(const InputError& error) {
  if (const auto* p = dynamic_cast<const ParameterError*>(&error))
    return p->message(commandLineSpelling(p->parameter()));
  return error.what();
}

/// Internal invariant check that stays on in release builds; throws std::logic_error.
#define KINVIS_CHECK(cond, msg)                                                          \
  do {                                                                                   \
    if (!(cond))                                                                         \
      throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) +    \
                             ": internal check failed: " #cond ": " + std::string(msg)); \
  } while (0)

}  // namespace kinvis
