#include "kinvis/render/batch_control.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>

namespace kinvis {

namespace {
volatile sig_atomic_t gInterrupted = 0;
extern "C" void onSignal(int) { gInterrupted = 1; }
}  // namespace

void installInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interruptRequested() { return gInterrupted != 0; }

void checkInterrupted() {
  if (gInterrupted) throw Interrupted();
}

ProgressBar::ProgressBar(int total, int enabled)
    : total_(total), enabled_(enabled < 0 ? isatty(2) != 0 : enabled != 0) {}

void ProgressBar::update(int done) {
  if (!enabled_) return;
  const double t = clock_.seconds();
  if (done < total_ && t - lastDraw_ < 0.2) return;
  lastDraw_ = t;
  const int width = 30;
  const int filled = total_ > 0 ? width * done / total_ : width;
  char bar[width + 1];
  for (int k = 0; k < width; ++k) bar[k] = k < filled ? '#' : ' ';
  bar[width] = '\0';
  const double rate = t > 0 ? done / t : 0;
  const double left = rate > 0 ? (total_ - done) / rate : 0;
  std::fprintf(stderr, "\r[%s] %d/%d frames  %.1f frames/s  %.0f s left ", bar, done, total_,
               rate, left);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace kinvis
