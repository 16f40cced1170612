// Writes the user-like test volumes (tests/support/user_volumes.hpp) to a directory, for the
// documentation images (scripts/make-doc-images) and for trying kinvis on data like users' by hand:
//   write_user_volumes DIR   ->  DIR/mri-head.nii.gz, DIR/ct-shell.nrrd, DIR/label-map.raw
// and one line per file with the options and isovalue a user would give.
#include <cstdio>
#include <filesystem>

#include "support/user_volumes.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: write_user_volumes DIR\n");
    return 2;
  }
  std::filesystem::create_directories(argv[1]);
  for (const kinvis::test::UserVolume& u : kinvis::test::userVolumes(argv[1]))
    std::printf("%s %s --iso %g\n", u.path.c_str(), u.options.c_str(), u.iso);
  return 0;
}
