// Atomic output files: the output path holds either what was there before or the complete new
// contents, never a part; a failure leaves no file (and no temporary) behind.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"

namespace kinvis {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const char* base = std::getenv("KINVIS_TEST_TMP");
  const fs::path dir = fs::path(base ? base : fs::temp_directory_path().string()) / ("core_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t entries(const fs::path& dir) {
  return size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFile, WritesTheWholeFileAndLeavesNoTemporary) {
  const fs::path dir = freshDir("write");
  const std::string big(1 << 20, 'x');
  writeFileAtomic((dir / "out.json").string(), big);
  EXPECT_EQ(slurp(dir / "out.json"), big);
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, TheTemporaryIsBesideTheOutputUnderAnotherName) {
  const fs::path dir = freshDir("temp");
  AtomicFile file((dir / "clip.mp4").string());
  const fs::path temp(file.tempPath());
  EXPECT_EQ(temp.parent_path(), dir);         // same file system: rename is atomic
  EXPECT_EQ(temp.extension(), ".mp4");        // writers that go by the extension still work
  EXPECT_NE(temp.filename(), "clip.mp4");
  EXPECT_EQ(temp.filename().string()[0], '.');  // hidden while it is written
  EXPECT_FALSE(fs::exists(dir / "clip.mp4"));
}

TEST(AtomicFile, ReplacesAnExistingFileByRenameNotInPlace) {
  const fs::path dir = freshDir("replace");
  const fs::path out = dir / "frame.png";
  std::ofstream(out) << "old contents";
  // A second name for the old file: had the new contents been written into it in place, this
  // would see them (or a mix). Replaced by rename, it keeps the old file whole.
  fs::create_hard_link(out, dir / "old-link");
  struct stat before {};
  ASSERT_EQ(stat(out.c_str(), &before), 0);
  {
    AtomicFile file(out.string());
    std::ofstream(file.tempPath()) << "new contents, longer than the old";
    EXPECT_EQ(slurp(out), "old contents");  // until commit the old file is there, unchanged
    file.commit();
  }
  struct stat after {};
  ASSERT_EQ(stat(out.c_str(), &after), 0);
  EXPECT_NE(before.st_ino, after.st_ino);
  EXPECT_EQ(slurp(out), "new contents, longer than the old");
  EXPECT_EQ(slurp(dir / "old-link"), "old contents");
  EXPECT_EQ(entries(dir), 2u);  // the file and the link: no temporary
}

TEST(AtomicFile, AFailureBeforeCommitLeavesNothingAtTheOutputPath) {
  const fs::path dir = freshDir("fail");
  const fs::path out = dir / "bake.kvtrack";
  try {
    AtomicFile file(out.string());
    std::ofstream(file.tempPath()) << "half a file";
    throw std::runtime_error("writer failed half way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(entries(dir), 0u);  // the temporary went too
}

TEST(AtomicFile, AFailureBeforeCommitKeepsTheOldFile) {
  const fs::path dir = freshDir("keep");
  const fs::path out = dir / "results.csv";
  std::ofstream(out) << "a,b\n1,2\n";
  {
    AtomicFile file(out.string());
    std::ofstream(file.tempPath()) << "a,b\n";
  }  // not committed
  EXPECT_EQ(slurp(out), "a,b\n1,2\n");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, AWriteThatCannotHappenIsAnInputErrorAndLeavesNoFile) {
  const fs::path dir = freshDir("cannot");
  const fs::path out = dir / "out.txt";
  // The temporary cannot be opened for writing (a directory is in its place).
  const std::string temp = AtomicFile(out.string()).tempPath();  // the same name in this process
  fs::create_directories(fs::path(temp) / "busy");
  EXPECT_THROW(writeFileAtomic(out.string(), "contents"), InputError);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(fs::path(temp) / "busy"));  // what was in the way is left alone
  // The output's place is a non-empty directory: the rename fails, the temporary goes.
  fs::remove_all(dir);
  fs::create_directories(dir / "out.txt" / "inside");
  EXPECT_THROW(writeFileAtomic(out.string(), "contents"), InputError);
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, AMissingDirectoryIsAnInputErrorNamingThePath) {
  const fs::path dir = freshDir("missing");
  const std::string out = (dir / "nowhere" / "a.png").string();
  try {
    AtomicFile file(out);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), out);
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_THROW(AtomicFile((dir / "").string()), InputError);  // a directory, not a file name
  EXPECT_EQ(entries(dir), 0u);
}

TEST(AtomicFile, AnUnwritableDirectoryIsAnInputError) {
  if (geteuid() == 0) GTEST_SKIP() << "root may write anywhere";
  const fs::path dir = freshDir("readonly");
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(AtomicFile((dir / "a.png").string()), InputError);
  fs::permissions(dir, fs::perms::owner_all);
}

}  // namespace
}  // namespace kinvis
