#include "kinvis/core/log.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace kinvis::log {
namespace {
std::atomic<int> gVerbosity{1};
std::mutex gSinkMutex;
Sink gSink;

void emit(Level level, const char* prefix, const std::string& message) {
  std::lock_guard lock(gSinkMutex);
  if (gSink) return gSink(level, message);
  std::fprintf(stderr, "kinvis: %s%s\n", prefix, message.c_str());
}
}  // namespace

Sink setSink(Sink sink) {
  std::lock_guard lock(gSinkMutex);
  std::swap(sink, gSink);
  return sink;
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
