#include "kinvis/core/log.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace kinvis::log {
namespace {
std::atomic<int> gVerbosity{1};
std::mutex gSinkMutex;
Sink gSink;
std::mutex gSpellingMutex;
Spelling gSpelling;

void emit(Level level, const char* prefix, const std::string& message) {
  Sink sink;
  {
    std::lock_guard lock(gSinkMutex);
    sink = gSink;
  }
  // Called outside the lock: a sink that waits on something (Python's GIL) never holds up a thread
  // that holds that and logs.
  if (sink) return sink(level, message);
  std::fprintf(stderr, "kinvis: %s%s\n", prefix, message.c_str());
}
}  // namespace

Sink setSink(Sink sink) {
  std::lock_guard lock(gSinkMutex);
  std::swap(sink, gSink);
  return sink;
}

Spelling setSpelling(Spelling spelling) {
  std::lock_guard lock(gSpellingMutex);
  std::swap(spelling, gSpelling);
  return spelling;
}

std::string spelled(const std::string& parameter) {
  std::lock_guard lock(gSpellingMutex);
  return gSpelling ? gSpelling(parameter) : parameter;
}

void setVerbosity(int level) { gVerbosity = level; }
int verbosity() { return gVerbosity; }
void info(const std::string& message) {
  if (gVerbosity >= 1) emit(Level::Info, "", message);
}
void warning(const std::string& message) { emit(Level::Warning, "warning: ", message); }
void debug(const std::string& message) {
  if (gVerbosity >= 2) emit(Level::Debug, "debug: ", message);
}

}  // namespace kinvis::log
