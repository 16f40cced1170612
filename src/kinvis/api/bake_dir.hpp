#pragma once
// A bake directory (docs/baking.md): manifest.json describes what was baked and lists every data
// file with its size, so `kinvis play` finds a truncated or mixed-up bake before reading it.
// The directory is written under a temporary name and renamed when complete.
#include <nlohmann/json.hpp>
#include <map>
#include <string>

namespace kinvis {

/// Version of the bake format this kinvis writes (and the newest it reads).
constexpr int kBakeFormatVersion = 1;

/// manifest.json, parsed.
struct BakeManifest {
  int version = kBakeFormatVersion;
  std::string kind;                      ///< "surface" or "volume"
  nlohmann::json info;                   ///< everything else: input, loop, atlas, volume, seam...
  std::map<std::string, uint64_t> files; ///< data file name -> size in bytes
};

/// Reads DIR/manifest.json and checks the version, the kind and every listed file's size.
/// Throws InputError(DIR/..., ...) for a missing, older/newer or inconsistent bake.
BakeManifest readBakeManifest(const std::string& dir);

/// A bake directory being written: files go to DIR.partial-PID; commit() writes the manifest
/// and renames it to DIR (replacing an earlier bake there). Destroyed uncommitted, it is removed.
class BakeDirWriter {
 public:
  /// Checks DIR's parent is writable and DIR is absent, empty or an earlier bake.
  explicit BakeDirWriter(std::string dir);
  ~BakeDirWriter();
  BakeDirWriter(const BakeDirWriter&) = delete;
  BakeDirWriter& operator=(const BakeDirWriter&) = delete;

  /// Path of data file `name` inside the temporary directory (write it there yourself).
  std::string pathOf(const std::string& name) const;
  /// Writes `bytes` as data file `name`.
  void write(const std::string& name, const std::string& bytes);
  /// Records a file written through pathOf (its size goes into the manifest).
  void added(const std::string& name);
  /// Writes manifest.json from `manifest` (files filled in here) and renames the directory.
  void commit(BakeManifest manifest);

 private:
  std::string dir_, temp_;
  std::map<std::string, uint64_t> files_;
  bool committed_ = false;
};

}  // namespace kinvis
