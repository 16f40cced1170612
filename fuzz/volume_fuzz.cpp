// One volume format (FUZZ_EXT) through loadVolume: our header checks, then ITK. With
// FUZZ_DETACHED the input is a header (.mhd/.nhdr) and data.raw beside it holds 64 KiB of bytes;
// with FUZZ_DICOM the input is the one file of a series directory.
#include <cmath>

#include "fuzz_common.hpp"
#include "kinvis/io/load_volume.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool once = [] {
    kinvis::fuzz::quiet();
#ifdef FUZZ_DETACHED
    std::string bytes(65536, '\0');
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = char(i * 7 + (i >> 8));
    kinvis::fuzz::writeInput("data.raw", reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
#endif
    return true;
  }();
  (void)once;
#ifdef FUZZ_DICOM
  const std::filesystem::path dir = kinvis::fuzz::scratchDir() / "series";
  std::filesystem::create_directories(dir);
  kinvis::fuzz::writeInput("series/slice0000.dcm", data, size);
  const std::string path = dir.string();
#else
  const std::string path = kinvis::fuzz::writeInput(std::string("input") + FUZZ_EXT, data, size);
#endif
  kinvis::fuzz::expectInputErrorOnly([&] {
    const kinvis::ScalarVolume v = kinvis::loadVolume(path);
    // What loadVolume promises: finite samples and placement, positive spacing.
    for (float x : v.values)
      if (!std::isfinite(x)) std::abort();
    if (!(v.bounds().diagonal() >= 0)) std::abort();
  });
  return 0;
}
