#pragma once
// Scripts for running the viewer without a person (`kinvis view ... --script FILE`): one action
// per line, `FRAME ACTION ARGS...`, run at the start of that frame (0 = the first). Lines are
// checked when the file is read, so a typo fails before the window opens. Actions (docs/viewer.md):
//   set RULE.PARAM V | rule NAME on|off | speed V | lifetime V | budget N | view-budget on|off
//   orbit DAZ DEL | zoom F | pan DX DY | view NAME | reset
//   pause | resume | step N | panel on|off | shape NAME | color MODES | particle-size PX
//   tf-point FRACTION OPACITY (volumes: a rendering TF point at that fraction of the value range)
//   ptf iso V[,V2...] | ptf points S:W,S:W,... (volumes: set the particle TF, absolute scalars)
//   screenshot FILE | record FILE.mp4 | stop-record | save-preset FILE | load-preset FILE | quit
#include <string>
#include <vector>

namespace kinvis::app {

/// One scripted action.
struct ScriptAction {
  long frame = 0;                 ///< frame at whose start it runs
  std::string verb;               ///< the action name
  std::vector<std::string> args;  ///< its arguments, checked by readScript
  std::vector<double> numbers;    ///< numeric arguments, parsed (where the verb takes numbers)
  int line = 0;                   ///< line in the script, for messages
};

/// Parses the argument of `ptf iso V[,V2...]` (the isovalues) or `ptf points S:W,S:W,...`
/// (scalar, weight pairs flattened; scalars non-decreasing, weights in [0, 1], one > 0).
/// Throws InputError("ptf", "", what was expected).
std::vector<double> parsePtfArgument(const std::string& kind, const std::string& text);

/// Reads and checks a script; actions come out sorted by frame (stable: same frame keeps order).
/// Throws InputError(path, "line N", ...) with what was expected.
std::vector<ScriptAction> readScript(const std::string& path);

}  // namespace kinvis::app
