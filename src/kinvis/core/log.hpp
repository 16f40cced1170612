#pragma once
// All messages go through here (one module, as STYLE.md asks): info for progress, warning for
// problems that were worked around. Output is on stderr; stdout is kept for data.
#include <functional>
#include <string>

namespace kinvis::log {

/// How severe a message is.
enum class Level { Warning, Info, Debug };
/// Where messages go: a front end's own output (a Python logger, a GUI status line). Called on
/// the thread that logs, under a lock, so a sink never runs twice at once. Empty = stderr as
/// "kinvis: [warning: ]message", the default.
using Sink = std::function<void(Level, const std::string&)>;
/// Replaces the sink (empty restores stderr); returns the previous one.
Sink setSink(Sink sink);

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
