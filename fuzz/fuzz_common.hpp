#pragma once
// What every fuzz target shares: a private temporary directory for inputs that a reader wants as
// a file, and the rule that only an InputError (the program's one line and exit code 2) is an
// acceptable way to reject an input. Anything else that escapes is reported as a finding.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"

namespace kinvis::fuzz {

/// A directory of this process's own, made once, under TMPDIR.
inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(base ? base : "/tmp") /
                              ("kinvis-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes bytes to scratchDir()/name and returns the path.
inline std::string writeInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = scratchDir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p.string();
}

/// Runs f; an InputError is the expected rejection; any other exception aborts (a finding).
template <class F>
void expectInputErrorOnly(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinvis fuzz: not an InputError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "kinvis fuzz: a non-standard exception escaped\n");
    std::abort();
  }
}

/// No progress lines from the library (its warnings still show).
inline void quiet() { log::setVerbosity(0); }

}  // namespace kinvis::fuzz
