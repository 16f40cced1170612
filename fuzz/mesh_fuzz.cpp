// One mesh format (FUZZ_EXT) through loadMeshFile: our preflight, then assimp, welding and
// cleaning. The input is written to a file with that extension, as a user's file would be.
#include "fuzz_common.hpp"
#include "kinvis/io/load_mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool once = (kinvis::fuzz::quiet(), true);
  (void)once;
  const std::string path = kinvis::fuzz::writeInput(std::string("input") + FUZZ_EXT, data, size);
  kinvis::fuzz::expectInputErrorOnly([&] {
    kinvis::CleanReport report;
    const kinvis::TriMesh mesh = kinvis::loadMeshFile(path, &report);
    // What the program does next with a mesh: its bounds must be finite.
    if (mesh.faceCount() > 0 && !(mesh.bounds().diagonal() >= 0)) std::abort();
  });
  return 0;
}
