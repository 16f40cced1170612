// The sample type an ITK-read volume was stored as reaches `kinvis info --json` (stored_type), in
// the raw reader's spelling: float32 for float NIfTI and NRRD written by writeImageVolume, uint8
// and int16 for NRRD files written by hand.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"
#include "kinvis/io/load_volume.hpp"

namespace {

namespace fs = std::filesystem;

std::string storedType(const fs::path& file) {
  const kinvis::test::RunResult r =
      kinvis::test::run("'" KINVIS_EXE "' info '" + file.string() + "' --json 2>/dev/null");
  EXPECT_EQ(r.code, 0) << r.output;
  if (r.code != 0) return "";
  return nlohmann::json::parse(r.output).value("stored_type", "");
}

kinvis::ScalarVolume ramp() {
  kinvis::ScalarVolume v;
  v.dims = kinvis::Vec3i(4, 5, 6);
  v.values.resize(v.voxelCount());
  for (size_t i = 0; i < v.values.size(); ++i) v.values[i] = float(i % 7) * 0.5f;
  return v;
}

fs::path handNrrd(const fs::path& dir, const std::string& name, const std::string& type,
                  size_t bytesPer) {
  const fs::path p = dir / name;
  std::ofstream out(p, std::ios::binary);
  out << "NRRD0004\ntype: " << type
      << "\ndimension: 3\nsizes: 4 5 6\nencoding: raw\nendian: little\n\n";
  for (int i = 0; i < 4 * 5 * 6; ++i)
    for (size_t b = 0; b < bytesPer; ++b) out.put(char(b == 0 ? i % 7 : 0));
  return p;
}

TEST(VolumeStoredType, FloatNiftiAndNrrdReportFloat32) {
  const fs::path dir = kinvis::test::freshDir("stored_type");
  for (const char* name : {"ramp.nii", "ramp.nii.gz", "ramp.nrrd"}) {
    const fs::path p = dir / name;
    kinvis::writeImageVolume(p.string(), ramp(), std::string(name).ends_with(".gz"));
    EXPECT_EQ(storedType(p), "float32") << name;
  }
}

TEST(VolumeStoredType, IntegerNrrdReportsItsType) {
  const fs::path dir = kinvis::test::freshDir("stored_type_int");
  EXPECT_EQ(storedType(handNrrd(dir, "u8.nrrd", "uint8", 1)), "uint8");
  EXPECT_EQ(storedType(handNrrd(dir, "i16.nrrd", "short", 2)), "int16");
}

}  // namespace
