#pragma once
// All messages go through here (one module, as STYLE.md asks): info for progress, warning for
// problems that were worked around. Output is on stderr; stdout is kept for data.
#include <functional>
#include <string>

namespace kinvis::log {

/// How severe a message is.
enum class Level { Warning, Info, Debug };
/// Where messages go: a front end's own output (a Python logger, a GUI status line). Called on
/// the thread that logs, with no lock held: threads that log at once call it at once. Empty =
/// stderr as "kinvis: [warning: ]message" (one write per message), the default.
using Sink = std::function<void(Level, const std::string&)>;
/// Replaces the sink (empty restores stderr); returns the previous one.
Sink setSink(Sink sink);

/// How a front end spells one of the library's parameters (an API name: "iso", "max_memory",
/// "pcd.k") where a message tells the user what to change: the command line --max-memory, Python
/// max_memory=. Empty = the API name itself, the default.
using Spelling = std::function<std::string(const std::string& parameter)>;
/// Replaces the spelling (empty restores the API names); returns the previous one.
Spelling setSpelling(Spelling spelling);
/// `parameter` as the front end spells it, for a message's hint ("; " + spelled("iso") + " to
/// change").
std::string spelled(const std::string& parameter);

/// Verbosity: 0 = warnings only, 1 = info (default), 2 = debug.
void setVerbosity(int level);
/// Current verbosity.
int verbosity();
/// A progress or status line (shown at verbosity >= 1).
void info(const std::string& message);
/// A problem that was worked around, e.g. dropped degenerate triangles (always shown).
void warning(const std::string& message);
/// Detail for developers (verbosity >= 2).
void debug(const std::string& message);

}  // namespace kinvis::log
