#include "kinvis/core/log.hpp"

#include <atomic>
#include <cstdio>

namespace kinvis::log {
namespace {
std::atomic<int> gVerbosity{1};
void emit(const char* prefix, const std::string& message) {
  std::fprintf(stderr, "kinvis: %s%s\n", prefix, message.c_str());
}
}  // namespace

void setVerbosity(int level) { gVerbosity = level; }
int verbosity() { return gVerbosity; }
void info(const std::string& message) {
  if (gVerbosity >= 1) emit("", message);
}
void warning(const std::string& message) { emit("warning: ", message); }
void debug(const std::string& message) {
  if (gVerbosity >= 2) emit("debug: ", message);
}

}  // namespace kinvis::log
