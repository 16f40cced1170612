#include "kinvis/core/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const fs::path p(path_);
  if (p.filename().empty()) throw InputError(path_, "", "not a file name");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(path_, "", "directory '" + dir.string() + "' does not exist");
  if (access(dir.c_str(), W_OK) != 0)
    throw InputError(path_, "", "directory '" + dir.string() + "' is not writable");
  std::string name = ".";
  name += p.stem().string();
  name += ".partial-" + std::to_string(getpid());
  name += p.extension().string();
  temp_ = (dir / name).string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw InputError(path_, "", "cannot write: " + ec.message());
  committed_ = true;
}

void writeFileAtomic(const std::string& path, const std::string& contents) {
  AtomicFile file(path);
  {
    std::ofstream out(file.tempPath(), std::ios::binary);
    out << contents;
    out.close();
    if (!out) throw InputError(path, "", "cannot write (disk full or no permission?)");
  }
  file.commit();
}

}  // namespace kinvis
