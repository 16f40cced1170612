#pragma once
// Small file and text helpers shared by the volume header readers that run before ITK
// (volume_preflight.cpp, volume_header.cpp) and the ITK reader. Internal to the io layer.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace kinvis::volume_file {

/// `s` in lower case (ASCII).
inline std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

/// Whether `s` ends with `e`.
inline bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

/// The first `bytes` bytes of a file (fewer when it is shorter; none when it cannot be read).
inline std::string head(const std::string& path, size_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string s(bytes, '\0');
  in.read(s.data(), std::streamsize(bytes));
  s.resize(size_t(in.gcount()));
  return s;
}

/// File size in bytes, 0 when it cannot be read.
inline uint64_t sizeOf(const std::string& path) {
  std::error_code ec;
  const auto s = std::filesystem::file_size(path, ec);
  return ec ? 0 : uint64_t(s);
}

/// `name` resolved against the directory of `path` (a detached data file), unless absolute.
inline std::string sibling(const std::string& path, const std::string& name) {
  const std::filesystem::path p(name);
  return p.is_absolute() ? name : (std::filesystem::path(path).parent_path() / p).string();
}

}  // namespace kinvis::volume_file
