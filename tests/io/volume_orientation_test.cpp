// Orientation metadata: a volume whose file gives an anatomical frame (NIfTI qform/sform code > 0,
// NRRD `space`, DICOM) is marked oriented; raw, VTK legacy, MetaImage, NRRD without a space,
// NIfTI with both codes 0 and builtins are not (docs/input-formats.md "Orientation").
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "kinvis/io/load_volume.hpp"

namespace kinvis {
namespace {

std::filesystem::path orientationDir() {
  const char* env = std::getenv("KINVIS_TEST_TMP");
  auto dir =
      (env ? std::filesystem::path(env) : std::filesystem::temp_directory_path() / "kinvis-test") /
      "orientation";
  std::filesystem::create_directories(dir);
  return dir;
}

ScalarVolume smallVolume() {
  ScalarVolume v;
  v.dims = Vec3i(4, 3, 5);
  v.spacing = Vec3d(1, 1, 2);
  v.source = "test";
  for (size_t i = 0; i < v.voxelCount(); ++i) v.values.push_back(float(i % 7));
  return v;
}

std::string write(const std::string& name) {
  const std::string path = (orientationDir() / name).string();
  writeImageVolume(path, smallVolume());
  return path;
}

// A 2x2x2 float NRRD written by hand, with the given orientation lines.
std::string handNrrd(const std::string& name, const std::string& orientation) {
  const std::string path = (orientationDir() / name).string();
  std::ofstream out(path, std::ios::binary);
  out << "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\n"
      << orientation << "endian: little\nencoding: raw\n\n";
  const float zeros[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  out.write(reinterpret_cast<const char*>(zeros), sizeof zeros);
  return path;
}

TEST(VolumeOrientation, NiftiIsOrientedByItsQformOrSformCode) {
  const std::string path = write("coded.nii");
  EXPECT_TRUE(loadVolume(path).oriented);
  // The same file with qform_code and sform_code (int16 at bytes 252 and 254) set to 0.
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(bytes.size(), 256u);
  int16_t codes[2];
  std::memcpy(codes, bytes.data() + 252, sizeof codes);
  ASSERT_GT(codes[0] + codes[1], 0) << "ITK wrote no orientation codes";
  std::memset(bytes.data() + 252, 0, 4);
  const std::string uncoded = (orientationDir() / "uncoded.nii").string();
  std::ofstream(uncoded, std::ios::binary) << bytes;
  EXPECT_FALSE(loadVolume(uncoded).oriented);
  EXPECT_TRUE(loadVolume(write("coded.nii.gz")).oriented);
}

TEST(VolumeOrientation, NrrdIsOrientedByANamedSpace) {
  EXPECT_FALSE(loadVolume(handNrrd("plain.nrrd", "spacings: 1 1 2\n")).oriented);
  EXPECT_FALSE(
      loadVolume(handNrrd("dimension-only.nrrd",
                          "space dimension: 3\nspace directions: (1,0,0) (0,1,0) (0,0,2)\n"))
          .oriented);
  EXPECT_TRUE(loadVolume(handNrrd("lps.nrrd",
                                  "space: left-posterior-superior\n"
                                  "space directions: (1,0,0) (0,1,0) (0,0,2)\n"))
                  .oriented);
  // RAS becomes LPS in ITK: the axes flip, the volume is still oriented.
  const ScalarVolume ras =
      loadVolume(handNrrd("ras.nrrd", "space: RAS\nspace directions: (1,0,0) (0,1,0) (0,0,2)\n"));
  EXPECT_TRUE(ras.oriented);
  EXPECT_NEAR(ras.direction(0, 0), -1.0, 1e-9);
  EXPECT_NEAR(ras.direction(1, 1), -1.0, 1e-9);
  EXPECT_TRUE(loadVolume(write("itk.nrrd")).oriented);  // ITK always writes an LPS space
}

TEST(VolumeOrientation, DicomIsOrientedAndOtherFormatsAreNot) {
  const std::string dicom = (orientationDir() / "dicom").string();
  std::filesystem::remove_all(dicom);
  writeDicomSeries(dicom, smallVolume());
  EXPECT_TRUE(loadVolume(dicom).oriented);
  EXPECT_FALSE(loadVolume(write("plain.mha")).oriented);
  EXPECT_FALSE(loadVolume(write("plain.vtk")).oriented);
  EXPECT_FALSE(loadVolume("builtin:sphere-field?n=12").oriented);
  const std::string raw = (orientationDir() / "plain.raw").string();
  std::ofstream(raw, std::ios::binary) << std::string(8, '\0');
  RawVolumeOptions options;
  options.dims = Vec3i(2, 2, 2);
  EXPECT_FALSE(loadVolume(raw, options).oriented);
}

}  // namespace
}  // namespace kinvis
