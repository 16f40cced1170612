#pragma once
// The little-endian binary files of a bake directory: an 8-byte magic, a format version, then
// plain values and arrays. Reading checks every length against what is left, so a truncated or
// damaged file is one InputError naming the file and byte, never a crash or a huge allocation.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "kinvis/core/error.hpp"

namespace kinvis {

/// Appends values to a byte buffer.
class BinaryWriter {
 public:
  /// Starts a file with its magic (exactly 8 characters) and version.
  BinaryWriter(const char (&magic)[9], uint32_t version) {
    bytes_.append(magic, 8);
    put(version);
  }
  /// Appends one plain value (a number, an array of numbers, a fixed-size Eigen vector).
  template <class T>
  void put(const T& value) {
    static_assert(std::is_standard_layout_v<T> && !std::is_pointer_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  /// Appends an array as a 64-bit count followed by its elements.
  template <class T>
  void putArray(const std::vector<T>& values) {
    put(uint64_t(values.size()));
    putRaw(values.data(), values.size() * sizeof(T));
  }
  /// Appends raw bytes.
  void putRaw(const void* data, size_t size) { bytes_.append(static_cast<const char*>(data), size); }
  /// The file contents.
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads values from a file's bytes, checking lengths.
class BinaryReader {
 public:
  /// Checks the magic and that the version is one this build reads (1..maxVersion).
  BinaryReader(std::string bytes, std::string source, const char (&magic)[9], uint32_t maxVersion)
      : bytes_(std::move(bytes)), source_(std::move(source)) {
    if (bytes_.size() < 12 || std::memcmp(bytes_.data(), magic, 8) != 0) {
      throw InputError(source_, "byte 0", std::string("not a kinvis bake file (expected '") + magic + "')");
    }
    pos_ = 8;
    version_ = get<uint32_t>();
    if (version_ == 0 || version_ > maxVersion) {
      throw InputError(source_, "byte 8", "format version " + std::to_string(version_) +
                                              " (this kinvis reads 1 to " + std::to_string(maxVersion) +
                                              "; bake it again with this version)");
    }
  }
  /// The file's format version.
  uint32_t version() const { return version_; }
  /// Reads one value.
  template <class T>
  T get() {
    static_assert(std::is_standard_layout_v<T> && !std::is_pointer_v<T>);
    T value;
    getRaw(&value, sizeof(T));
    return value;
  }
  /// Reads an array written by putArray; `expected` (if not SIZE_MAX) is the count it must have.
  template <class T>
  std::vector<T> getArray(size_t expected = SIZE_MAX) {
    const size_t at = pos_;
    const uint64_t n = get<uint64_t>();
    if (expected != SIZE_MAX && n != expected) {
      fail(at, "array of " + std::to_string(n) + " elements, expected " + std::to_string(expected));
    }
    if (n > (bytes_.size() - pos_) / sizeof(T)) fail(at, "truncated: array of " + std::to_string(n) + " elements");
    std::vector<T> values(n);
    getRaw(values.data(), n * sizeof(T));
    return values;
  }
  /// Reads raw bytes.
  void getRaw(void* out, size_t size) {
    if (size > bytes_.size() - pos_) fail(pos_, "truncated: " + std::to_string(size) + " more bytes expected");
    if (size == 0) return;  // `out` may be an empty vector's null data() (memcpy's UB, fuzz_bake_tracks)
    std::memcpy(out, bytes_.data() + pos_, size);
    pos_ += size;
  }
  /// Throws unless every byte was read.
  void expectEnd() const {
    if (pos_ != bytes_.size()) fail(pos_, std::to_string(bytes_.size() - pos_) + " unexpected trailing bytes");
  }
  /// Throws InputError at byte `at`.
  [[noreturn]] void fail(size_t at, const std::string& what) const {
    throw InputError(source_, "byte " + std::to_string(at), what);
  }
  /// Current byte offset.
  size_t position() const { return pos_; }
  /// The file name used in messages.
  const std::string& source() const { return source_; }

 private:
  std::string bytes_, source_;
  size_t pos_ = 0;
  uint32_t version_ = 0;
};

/// The whole contents of a file; InputError(path, ...) when it cannot be read.
std::string readFileBytes(const std::string& path);

}  // namespace kinvis
