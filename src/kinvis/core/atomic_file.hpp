#pragma once
// Output files are written under a temporary name in the same directory and renamed when
// complete, so a failure or Ctrl-C never leaves a half-written file (DESIGN.md, exit codes).
#include <string>

namespace kinvis {

/// A file being written. Write to tempPath(); commit() renames it to the final path; the
/// destructor removes the temporary if commit() was not called.
class AtomicFile {
 public:
  /// Checks that the directory of `path` exists and is writable; throws InputError otherwise.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The temporary path to write to (same directory, same extension).
  const std::string& tempPath() const { return temp_; }
  /// The final path.
  const std::string& path() const { return path_; }
  /// Renames the temporary file to the final path.
  void commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

/// Writes `contents` to `path` atomically.
void writeFileAtomic(const std::string& path, const std::string& contents);

}  // namespace kinvis
