// A bake directory's manifest.json (docs/baking.md): version, kind and the listed files' sizes
// are checked before `kinvis play` reads any data. The directory also holds two data files
// (tracks.bin of 64 bytes, volume.bin of 0), so size checks meet both matching and wrong sizes.
#include "kinvis/api/bake_dir.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool once = [] {
    kinvis::fuzz::quiet();
    std::filesystem::create_directories(kinvis::fuzz::scratchDir() / "bake");
    const std::string bytes(64, 'x');
    kinvis::fuzz::writeInput("bake/tracks.bin", reinterpret_cast<const uint8_t*>(bytes.data()), 64);
    kinvis::fuzz::writeInput("bake/volume.bin", nullptr, 0);
    return true;
  }();
  (void)once;
  kinvis::fuzz::writeInput("bake/manifest.json", data, size);
  kinvis::fuzz::expectInputErrorOnly(
      [&] { (void)kinvis::readBakeManifest((kinvis::fuzz::scratchDir() / "bake").string()); });
  return 0;
}
