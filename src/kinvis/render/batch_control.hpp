#pragma once
// Batch-run helpers: Ctrl-C handling (stop cleanly, so outputs are discarded, never half-written)
// and a progress bar on stderr shown only when stderr is a terminal.
#include <stdexcept>

#include "kinvis/core/timer.hpp"

namespace kinvis {

/// Thrown by checkInterrupted() after SIGINT or SIGTERM; unwinding discards unfinished outputs.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

/// Installs SIGINT/SIGTERM handlers that only set a flag (idempotent).
void installInterruptHandler();
/// Throws Interrupted when a signal arrived since installInterruptHandler().
void checkInterrupted();
/// Whether a signal arrived since installInterruptHandler().
bool interruptRequested();

/// "[#####     ] 120/300 frames  24.1 frames/s  7 s left" on stderr, redrawn in place.
class ProgressBar {
 public:
  /// enabled < 0: only when stderr is a terminal.
  explicit ProgressBar(int total, int enabled = -1);
  /// Reports `done` frames finished.
  void update(int done);
  /// Ends the line (if anything was drawn).
  void finish();

 private:
  int total_;
  bool enabled_, drawn_ = false;
  Stopwatch clock_;
  double lastDraw_ = -1;
};

}  // namespace kinvis
