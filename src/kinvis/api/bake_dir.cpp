#include "kinvis/api/bake_dir.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "kinvis/core/error.hpp"

namespace kinvis {

namespace fs = std::filesystem;

BakeManifest readBakeManifest(const std::string& dir) {
  const std::string path = (fs::path(dir) / "manifest.json").string();
  if (!fs::is_directory(dir)) throw InputError(dir, "", "not a directory (expected a bake made by kinvis bake)");
  std::ifstream file(path);
  if (!file) throw InputError(path, "", "missing: not a bake directory (make one with kinvis bake)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(file);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "byte " + std::to_string(e.byte), "not valid JSON");
  }
  BakeManifest m;
  try {
    if (j.at("format").get<std::string>() != "kinvis-bake") throw InputError(path, "format", "expected \"kinvis-bake\"");
    m.version = j.at("version").get<int>();
    m.kind = j.at("kind").get<std::string>();
    for (const auto& [name, size] : j.at("files").items()) m.files[name] = size.get<uint64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", std::string("incomplete manifest: ") + e.what());
  }
  if (m.version != kBakeFormatVersion) {
    throw InputError(path, "version", "bake format " + std::to_string(m.version) + "; this kinvis plays format " +
                                          std::to_string(kBakeFormatVersion) + " (bake it again)");
  }
  if (m.kind != "surface" && m.kind != "volume") throw InputError(path, "kind", "'" + m.kind + "': expected surface or volume");
  for (const auto& [name, size] : m.files) {
    const fs::path file = fs::path(dir) / name;
    std::error_code ec;
    const uint64_t actual = fs::file_size(file, ec);
    if (ec) throw InputError(file.string(), "", "missing (listed in manifest.json)");
    if (actual != size) {
      throw InputError(file.string(), "", std::to_string(actual) + " bytes, manifest.json says " +
                                              std::to_string(size) + " (truncated or from another bake)");
    }
  }
  m.info = std::move(j);
  return m;
}

BakeDirWriter::BakeDirWriter(std::string dir) : dir_(std::move(dir)) {
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  const fs::path target(dir_);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(parent)) throw InputError(dir_, "", "its parent directory does not exist");
  if (fs::exists(target)) {
    const bool empty = fs::is_directory(target) && fs::is_empty(target);
    if (!empty && !fs::exists(target / "manifest.json")) {
      throw InputError(dir_, "", "exists and is not a bake directory; choose another -o");
    }
  }
  temp_ = dir_ + ".partial-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(temp_, ec);
  if (!fs::create_directory(temp_, ec)) throw InputError(dir_, "", "cannot create " + temp_ + ": " + ec.message());
}

BakeDirWriter::~BakeDirWriter() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
}

std::string BakeDirWriter::pathOf(const std::string& name) const { return (fs::path(temp_) / name).string(); }

void BakeDirWriter::write(const std::string& name, const std::string& bytes) {
  std::ofstream file(pathOf(name), std::ios::binary);
  file.write(bytes.data(), std::streamsize(bytes.size()));
  file.close();
  if (!file) throw InputError(pathOf(name), "", "write failed (disk full?)");
  added(name);
}

void BakeDirWriter::added(const std::string& name) { files_[name] = fs::file_size(pathOf(name)); }

void BakeDirWriter::commit(BakeManifest manifest) {
  nlohmann::json j = manifest.info;
  j["format"] = "kinvis-bake";
  j["version"] = kBakeFormatVersion;
  j["kind"] = manifest.kind;
  j["files"] = files_;
  write("manifest.json", j.dump(2) + "\n");
  files_.erase("manifest.json");
  std::error_code ec;
  const std::string old = dir_ + ".old-" + std::to_string(::getpid());
  if (fs::exists(dir_)) fs::rename(dir_, old, ec);
  if (ec) throw InputError(dir_, "", "cannot replace the earlier bake: " + ec.message());
  fs::rename(temp_, dir_, ec);
  if (ec) throw InputError(dir_, "", "cannot rename " + temp_ + ": " + ec.message());
  committed_ = true;
  fs::remove_all(old, ec);
}

}  // namespace kinvis
