// Volume readers: every format round-trips a small volume written by the test (through ITK, or
// byte by byte for raw) with the same values, spacing, origin and direction; bad input is an
// InputError (exit 2), never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <zlib.h>

#include "kinvis/core/error.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/io/volume/volume_header.hpp"
#include "kinvis/io/volume/volume_preflight.hpp"

namespace kinvis {
namespace {

std::filesystem::path volumeDir() {
  const char* env = std::getenv("KINVIS_TEST_TMP");
  auto dir = (env ? std::filesystem::path(env) : std::filesystem::temp_directory_path() / "kinvis-test") / "volumes";
  std::filesystem::create_directories(dir);
  return dir;
}

ScalarVolume testVolume(bool rotated) {
  ScalarVolume v;
  v.dims = Vec3i(7, 5, 4);
  v.spacing = Vec3d(0.5, 0.75, 2.0);
  v.origin = Vec3d(-3.0, 1.5, 10.0);
  if (rotated) v.direction = Eigen::AngleAxisd(0.4, Vec3d(0, 0, 1)).toRotationMatrix();
  v.source = "test";
  for (size_t i = 0; i < v.voxelCount(); ++i) v.values.push_back(float((i * 37) % 251));
  return v;
}

void expectSame(const ScalarVolume& a, const ScalarVolume& b, bool direction, const std::string& what) {
  EXPECT_EQ(a.dims, b.dims) << what;
  EXPECT_LT((a.spacing - b.spacing).norm(), 1e-5) << what;
  EXPECT_LT((a.origin - b.origin).norm(), 1e-4) << what;
  if (direction) {
    EXPECT_LT((a.direction - b.direction).norm(), 1e-5) << what;
  }
  ASSERT_EQ(a.values.size(), b.values.size()) << what;
  for (size_t i = 0; i < a.values.size(); ++i) ASSERT_EQ(a.values[i], b.values[i]) << what << " sample " << i;
}

TEST(VolumeFormats, ItkFormatsRoundTrip) {
  struct Case { std::string name; bool compress, direction; };
  for (const Case& c : {Case{"v.nrrd", false, true}, Case{"vz.nrrd", true, true}, Case{"v.nhdr", true, true},
                        Case{"v.nii", false, true}, Case{"v.nii.gz", false, true}, Case{"v.mha", false, true},
                        Case{"v.mhd", false, true}, Case{"v.vtk", false, false}}) {
    const ScalarVolume v = testVolume(c.direction);
    const std::string path = (volumeDir() / c.name).string();
    writeImageVolume(path, v, c.compress);
    EXPECT_TRUE(isVolumeInput(path));
    expectSame(v, loadVolume(path), c.direction, c.name);
  }
}

// Issue 19: a scan of more than 2^24 samples in a format that can stream is read slab by slab of
// slices, so that it is held once, as floats, not beside ITK's whole copy. 300x240x240 is two
// slabs, the second a partial one; every sample and the placement must come through.
TEST(VolumeFormats, LargeScansAreReadInSlabsWithEverySample) {
  ScalarVolume v;
  v.dims = Vec3i(300, 240, 240);
  v.spacing = Vec3d(0.5, 0.75, 1.25);
  v.origin = Vec3d(-30.0, 15.0, 100.0);
  v.direction = Eigen::AngleAxisd(0.3, Vec3d(1, 2, 0).normalized()).toRotationMatrix();
  v.source = "test";
  v.values.resize(v.voxelCount());
  for (size_t i = 0; i < v.voxelCount(); ++i) v.values[i] = float((i * 7919) % 4093);
  for (const char* name : {"large.mhd", "large.nrrd"}) {
    const std::string path = (volumeDir() / name).string();
    writeImageVolume(path, v, false);
    expectSame(v, loadVolume(path), true, name);
    std::filesystem::remove(path);
    std::filesystem::remove((volumeDir() / "large.raw").string());
  }
}

TEST(VolumeFormats, LargeScansInSlabsKeepTheirStoredTypeAndByteOrder) {
  // Over 2^24 samples, so read slab by slab: each stored type as it is in the file, either byte
  // order, converted to float.
  const Vec3i dims(300, 240, 240);
  const size_t n = size_t(dims.prod());
  const auto expected = [](size_t i, bool isSigned) { return double(int64_t(i * 7919 % 60013) - (isSigned ? 30000 : 0)); };
  struct Case {
    const char* type;
    int bytes;
    bool isSigned, msb;
  };
  for (const Case c : {Case{"MET_USHORT", 2, false, false}, Case{"MET_SHORT", 2, true, true}, Case{"MET_UCHAR", 1, false, false},
                       Case{"MET_INT", 4, true, true}}) {
    const std::string header = (volumeDir() / "typed.mhd").string(), data = (volumeDir() / "typed.raw").string();
    {
      std::ofstream h(header);
      h << "ObjectType = Image\nNDims = 3\nDimSize = 300 240 240\nElementSpacing = 1 1 1\nElementType = " << c.type
        << "\nElementByteOrderMSB = " << (c.msb ? "True" : "False") << "\nElementDataFile = typed.raw\n";
      std::vector<char> raw(n * size_t(c.bytes));
      for (size_t i = 0; i < n; ++i) {
        const int64_t x = int64_t(c.bytes == 1 ? double(i % 251) : expected(i, c.isSigned));
        char b[8];
        std::memcpy(b, &x, 8);  // little-endian host: the low bytes first
        if (c.msb)
          for (int k = 0; k < c.bytes / 2; ++k) std::swap(b[k], b[c.bytes - 1 - k]);
        std::memcpy(&raw[i * size_t(c.bytes)], b, size_t(c.bytes));
      }
      std::ofstream(data, std::ios::binary).write(raw.data(), std::streamsize(raw.size()));
    }
    const ScalarVolume v = loadVolume(header);
    ASSERT_EQ(v.dims, dims) << c.type;
    size_t wrong = 0;
    for (size_t i = 0; i < n; ++i)
      wrong += v.values[i] != float(c.bytes == 1 ? double(i % 251) : expected(i, c.isSigned));
    EXPECT_EQ(wrong, 0u) << c.type;
    std::filesystem::remove(header);
    std::filesystem::remove(data);
  }
}

// A study's directory with a 3-slice scout beside the scan: the scan is read, whichever series
// GDCM lists first (the first was read before, without a word). Scouts whose UIDs sort before and
// after the scan's, in files named before and after its.
TEST(VolumeFormats, DicomDirectoryOfSeveralSeriesReadsTheLargest) {
  const ScalarVolume scan = testVolume(false);  // 7 x 5 x 4: UID ...7.140.2
  for (const int width : {7, 11})  // 7 x 5 x 3 and 11 x 5 x 3: UIDs ...7.105.2 and ...7.165.2
    for (const char* prefix : {"0_", "z_"}) {
      const auto dir = volumeDir() / ("dicom-study-" + std::to_string(width) + prefix);
      const auto scoutDir = volumeDir() / "dicom-scout";
      std::filesystem::remove_all(dir);
      std::filesystem::remove_all(scoutDir);
      ScalarVolume scout = scan;
      scout.dims = Vec3i(width, 5, 3);
      scout.values.assign(scout.voxelCount(), 9.f);
      writeDicomSeries(dir.string(), scan);
      writeDicomSeries(scoutDir.string(), scout);
      for (const auto& e : std::filesystem::directory_iterator(scoutDir))
        std::filesystem::copy_file(e.path(), dir / (prefix + e.path().filename().string()));
      const ScalarVolume r = loadVolume(dir.string());
      EXPECT_EQ(r.dims, scan.dims) << dir;
      EXPECT_EQ(r.values, scan.values) << dir;
    }
}

TEST(VolumeFormats, DicomSeriesRoundTrips) {
  const ScalarVolume v = testVolume(false);
  const auto dir = volumeDir() / "dicom";
  std::filesystem::remove_all(dir);
  writeDicomSeries(dir.string(), v);
  EXPECT_TRUE(isVolumeInput(dir.string()));
  const ScalarVolume r = loadVolume(dir.string());
  EXPECT_EQ(r.dims, v.dims);
  EXPECT_NEAR(r.spacing.x(), v.spacing.x(), 1e-4);
  EXPECT_NEAR(r.spacing.y(), v.spacing.y(), 1e-4);
  EXPECT_NEAR(r.spacing.z(), v.spacing.z(), 1e-3);
  EXPECT_LT((r.origin - v.origin).norm(), 1e-3);
  EXPECT_EQ(r.values, v.values);

  // The same slices without the 128-byte preamble and "DICM" (older files): the length walk
  // follows them from byte 0 and lets them through; GDCM reads the same series.
  const auto bare = volumeDir() / "dicom-no-preamble";
  std::filesystem::remove_all(bare);
  std::filesystem::create_directories(bare);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 132u);
    ASSERT_EQ(bytes.compare(128, 4, "DICM"), 0);
    std::ofstream(bare / e.path().filename(), std::ios::binary) << bytes.substr(132);
  }
  const ScalarVolume b = loadVolume(bare.string());
  EXPECT_EQ(b.dims, v.dims);
  EXPECT_EQ(b.values, v.values);
}

// The fuzz finding without a preamble (825 MB declared in a 1 KB file, which GDCM allocated for
// 8 s) is refused by the length walk itself, before GDCM opens it; a text file is not walked.
// GDCM reads that file as explicit VR from byte 0 (its first element, (0000,0000), has a VR):
// the walk refuses it at the first element without one, where GDCM would start guessing and
// reach the 825 MB length.
TEST(VolumeFormats, DicomLengthWalkFollowsFilesWithoutThePreamble) {
  const std::string finding = std::string(KINVIS_SOURCE_DIR) +
                              "/tests/io/regressions/dicom_no_preamble_element_length_huge/slice0000.dcm";
  try {
    checkDicomLengths(finding);
    ADD_FAILURE() << "the walk let a file through on which GDCM allocates 825568823 bytes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(0008,0016) of an explicit VR data set has no VR"), std::string::npos)
        << e.what();
  }
  const std::string notes = (volumeDir() / "notes.txt").string();
  std::ofstream(notes) << "Series of 40 slices, 0.5 mm, scanned 2026-12-01.\n";
  EXPECT_NO_THROW(checkDicomLengths(notes));
}

RawVolumeOptions rawOpts(const std::string& dims, const std::string& type, const std::string& spacing = "",
                         size_t header = 0, const std::string& endian = "little") {
  return parseRawVolumeOptions({dims, type, spacing, header, endian});
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

TEST(VolumeFormats, RawBigEndianWithHeaderAndSpacing) {
  const std::string path = (volumeDir() / "v.raw").string();
  std::vector<unsigned char> bytes(16, 0xAB);  // header
  const int nx = 3, ny = 2, nz = 2;
  for (int i = 0; i < nx * ny * nz; ++i) {
    const int16_t value = int16_t(i * 300 - 1000);
    const uint16_t u = uint16_t(value);
    bytes.push_back(uint8_t(u >> 8)), bytes.push_back(uint8_t(u & 0xff));
  }
  writeBytes(path, bytes);
  const RawVolumeOptions raw = rawOpts("3,2,2", "i16", "1,2,3.5", 16, "big");
  EXPECT_TRUE(isVolumeInput(path, raw));
  const ScalarVolume v = loadVolume(path, raw);
  EXPECT_EQ(v.dims, Vec3i(3, 2, 2));
  EXPECT_EQ(v.spacing, Vec3d(1, 2, 3.5));
  for (int i = 0; i < nx * ny * nz; ++i) EXPECT_EQ(v.values[i], float(i * 300 - 1000));

  // f32 little-endian, every type size is checked against the file size.
  const std::string fpath = (volumeDir() / "f.raw").string();
  std::vector<unsigned char> fb(8 * 4);
  for (int i = 0; i < 8; ++i) {
    const float x = 0.25f * i;
    std::memcpy(&fb[4 * i], &x, 4);
  }
  writeBytes(fpath, fb);
  const ScalarVolume f = loadVolume(fpath, rawOpts("2,2,2", "f32"));
  EXPECT_EQ(f.values[7], 1.75f);
}

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no error";
}

// A series whose slices step off their orientation's normal (a CT's gantry tilt) was read as an
// upright grid: at 20 degrees the last of 12 slices lay 7.5 mm from where its file put it.
TEST(VolumeFormats, DicomSeriesWithAGantryTiltIsRefused) {
  auto tilted = [](double degrees) {
    ScalarVolume v = testVolume(false);
    const double t = degrees * M_PI / 180;
    v.direction.col(2) = Vec3d(0, std::sin(t), std::cos(t));  // written as each slice's position
    return v;
  };
  const auto dir = volumeDir() / "dicom-tilt";
  std::filesystem::remove_all(dir);
  writeDicomSeries(dir.string(), tilted(20));
  EXPECT_NE(errorOf([&] { loadVolume(dir.string()); })
                .find("the slices step 20 degrees off their orientation's normal (a gantry tilt: the last is 2.05 mm across"),
            std::string::npos)
      << errorOf([&] { loadVolume(dir.string()); });
  // Less than half a pixel across the whole stack: the positions' rounding, read as before.
  std::filesystem::remove_all(dir);
  writeDicomSeries(dir.string(), tilted(1));
  EXPECT_EQ(loadVolume(dir.string()).dims, testVolume(false).dims);
}

TEST(VolumeFormats, RawRejectsSizeMismatchTypeAndNaN) {
  const std::string path = (volumeDir() / "m.raw").string();
  writeBytes(path, std::vector<unsigned char>(100, 1));
  EXPECT_NE(errorOf([&] { loadVolume(path, rawOpts("4,4,4", "u8")); }).find("expected 0 header + 4,4,4"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { loadVolume(path, rawOpts("4,5,5", "u8", "", 1)); }).find("expected"), std::string::npos);
  EXPECT_EQ(errorOf([&] { loadVolume(path, rawOpts("4,5,5", "u8")); }), "no error");
  // The stored type as `kinvis info` prints it ("uint8", "int16") is a --type too.
  EXPECT_EQ(loadVolume(path, rawOpts("4,5,5", "uint8")).storedType, "uint8");
  EXPECT_EQ(loadVolume(path, rawOpts("5,5,2", "int16")).storedType, "int16");
  EXPECT_NE(errorOf([&] { loadVolume(path, rawOpts("4,5,5", "u12")); }).find("type: "), std::string::npos);
  EXPECT_NE(errorOf([&] { loadVolume(path, rawOpts("4,5", "u8")); }).find("dims: "), std::string::npos);
  EXPECT_NE(errorOf([&] { loadVolume(path, rawOpts("4,5,5", "u8", "1,0,1")); }).find("spacing: "), std::string::npos);
  EXPECT_NE(errorOf([&] { loadVolume(path, rawOpts("4,5,5", "u8", "", 0, "middle")); }).find("endian: "), std::string::npos);
  // A NaN sample names its voxel.
  const std::string npath = (volumeDir() / "nan.raw").string();
  std::vector<unsigned char> nb(8 * 4, 0);
  const float nan = std::nanf("");
  std::memcpy(&nb[4 * 5], &nan, 4);
  writeBytes(npath, nb);
  EXPECT_NE(errorOf([&] { loadVolume(npath, rawOpts("2,2,2", "f32")); }).find("voxel 1,0,1"), std::string::npos);
  // A .raw without --dims says what it needs.
  EXPECT_NE(errorOf([&] { loadVolume(path); }).find("needs its dims"), std::string::npos);
}

TEST(VolumeFormats, TruncatedAndMalformedFilesAreInputErrors) {
  const ScalarVolume v = testVolume(false);
  for (const std::string name : {"t.nrrd", "t.mha", "t.nii", "t.vtk"}) {
    const std::string path = (volumeDir() / name).string();
    writeImageVolume(path, v);
    const auto size = std::filesystem::file_size(path);
    std::filesystem::resize_file(path, size - 40);
    const std::string err = errorOf([&] { loadVolume(path); });
    EXPECT_NE(err, "no error") << name;
    EXPECT_EQ(err.find("wrong exception"), std::string::npos) << name << ": " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << name << ": " << err;
  }
  const std::string garbage = (volumeDir() / "g.nrrd").string();
  writeBytes(garbage, std::vector<unsigned char>(64, 'x'));
  EXPECT_NE(errorOf([&] { loadVolume(garbage); }), "no error");
  EXPECT_NE(errorOf([&] { loadVolume((volumeDir() / "missing.nii").string()); }).find("not found"), std::string::npos);
  // A 2-D image is not a volume.
  ScalarVolume flat = v;
  flat.dims.z() = 1;
  flat.values.resize(flat.voxelCount());
  const std::string fpath = (volumeDir() / "flat.nrrd").string();
  writeImageVolume(fpath, flat);
  EXPECT_NE(errorOf([&] { loadVolume(fpath); }), "no error");
}

// A volume file is read by the reader its extension names, and only that one is asked whether it
// can read the file (never ITK's probe of every reader: GDCM's asserts on a truncated DICOM
// stream whatever the file is named, tests/io/regressions/mhd_named_file_is_dicom_gdcm_assert.mhd).
TEST(VolumeFormats, EachExtensionNamesItsReader) {
  for (const auto& [name, reader] : std::vector<std::pair<std::string, std::string>>{
           {"a.mha", "MetaImageIO"}, {"A.MHD", "MetaImageIO"}, {"b.nrrd", "NrrdImageIO"},
           {"b.NHDR", "NrrdImageIO"}, {"c.nii", "NiftiImageIO"}, {"c.nii.gz", "NiftiImageIO"},
           {"C.Nii.Gz", "NiftiImageIO"}, {"d.vtk", "VTKImageIO"}, {"e.dcm", "GDCMImageIO"},
           {"f.raw", ""}, {"f.gz", ""}, {"g.png", ""}, {"mha", ""}})
    EXPECT_EQ(imageReaderName(name), reader) << name;
}

// A valid file of one format named as another is refused in one line by the reader its name
// chooses (a NRRD named .nii is not a NIfTI-1 file), not read by whichever reader claims it.
TEST(VolumeFormats, AFileNamedAsAnotherFormatIsRefused) {
  const ScalarVolume v = testVolume(false);
  const std::vector<std::string> written = {"w.nrrd", "w.mha", "w.nii", "w.vtk"};
  for (const std::string& source : written) {
    const std::string from = (volumeDir() / source).string();
    writeImageVolume(from, v);
    expectSame(v, loadVolume(from), false, source);
    const std::string sourceReader = imageReaderName(from);
    for (const std::string ext : {".mha", ".mhd", ".nrrd", ".nhdr", ".nii", ".vtk"}) {
      const std::string to = (volumeDir() / ("misnamed-" + source.substr(2) + ext)).string();
      if (imageReaderName(to) == sourceReader) continue;
      std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
      const std::string err = errorOf([&] { loadVolume(to); });
      EXPECT_EQ(err.rfind(to + ":", 0), 0u) << err;
      EXPECT_EQ(err.find('\n'), std::string::npos) << err;
      EXPECT_EQ(err.find("(0x"), std::string::npos) << "an ITK object's address: " << err;
      // What refuses it: the reader the name chose (NRRD, NIfTI), or the MetaImage header check
      // that runs before MetaIO (a binary header is not KEY = VALUE lines); VTK's reader takes
      // any .vtk and then finds it cannot read it.
      const std::string why = ext == ".nrrd" || ext == ".nhdr" ? "not a NRRD file as its extension says"
                              : ext == ".nii"                  ? "not a NIfTI-1 file as its extension says"
                              : ext == ".vtk"                  ? ""
                                                               : "expected KEY = VALUE";
      EXPECT_NE(err.find(why), std::string::npos) << err;
    }
    // The extension in any case names the format; MetaIO alone reads only lower-case names, and
    // kinvis says so rather than that the file is not a MetaImage header.
    std::string upperExt = source.substr(1);
    for (char& c : upperExt) c = char(std::toupper(static_cast<unsigned char>(c)));
    const std::string upper = (volumeDir() / ("W-UPPER" + upperExt)).string();
    std::filesystem::copy_file(from, upper, std::filesystem::copy_options::overwrite_existing);
    if (upperExt == ".MHA")
      EXPECT_NE(errorOf([&] { loadVolume(upper); }).find("only when its name ends in .mha in lower case"),
                std::string::npos);
    else
      expectSame(v, loadVolume(upper), false, upper);
  }
}

// The MetaImage header check reads keys as MetaIO does: ':' separates as '=' does, so a header
// written with colons is read, and its NDims checked (`NDims: 2147483648` hung MetaIO while the
// check saw no key at all); a key whose value is not on its line is refused at that line.
TEST(VolumeFormats, MetaImageKeysAreReadAsMetaIOReadsThem) {
  const std::string header = "ObjectType: Image\nNDims: 3\nDimSize: 2 2 2\nElementType: MET_UCHAR\n";
  const std::string colons = (volumeDir() / "colons.mha").string();
  std::ofstream(colons, std::ios::binary) << header << "ElementDataFile: LOCAL\n" << "ABCDEFGH";
  const ScalarVolume v = loadVolume(colons);
  EXPECT_EQ(v.dims, Vec3i(2, 2, 2));
  ASSERT_EQ(v.values.size(), 8u);
  EXPECT_EQ(v.values[0], float('A'));
  EXPECT_EQ(v.values[7], float('H'));

  const std::string huge = (volumeDir() / "colons-huge.mha").string();
  std::ofstream(huge, std::ios::binary) << "ObjectType: Image\nNDims: 2147483648\nElementDataFile: LOCAL\nABCDEFGH";
  EXPECT_NE(errorOf([&] { loadVolume(huge); }).find(":line 2: NDims = '2147483648': expected 3"), std::string::npos);

  const std::string alone = (volumeDir() / "key-alone.mha").string();
  std::ofstream(alone, std::ios::binary) << "ObjectType = Image\nNDims\n= 3\nDimSize = 2 2 2\n"
                                         << "ElementType = MET_UCHAR\nElementDataFile = LOCAL\nABCDEFGH";
  EXPECT_NE(errorOf([&] { loadVolume(alone); }).find(":line 2: expected KEY = VALUE, found a line without '='"),
            std::string::npos);

  // A key is cut at a NUL after its ending blanks are trimmed, not before: `NDims<NUL>x` is
  // NDims, `ElementDataFile <NUL>]` is no ElementDataFile, so MetaIO reads on past it
  // (fuzz_volume_mha: it read into a data file pattern and overflowed a buffer; the check had
  // stopped there, tests/io/regressions/mha_data_file_key_blank_before_nul_metaio_overflow.mha).
  const std::string nul = (volumeDir() / "key-nul.mha").string();
  std::ofstream(nul, std::ios::binary) << "ObjectType = Image\nNDims" << std::string(1, '\0') << "x = 3\nDimSize = 2 2 2\n"
                                       << "ElementType = MET_UCHAR\nElementDataFile = LOCAL\nABCDEFGH";
  EXPECT_EQ(loadVolume(nul).dims, Vec3i(2, 2, 2));
  const std::string blankNul = (volumeDir() / "key-blank-nul.mha").string();
  std::ofstream(blankNul, std::ios::binary) << "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
                                            << "ElementDataFile " << std::string(1, '\0') << "] = LOCAL\n"
                                            << "ElementDataFile = slice%d.raw 1 2\nABCDEFGH";
  EXPECT_NE(errorOf([&] { loadVolume(blankNul); }).find(":line 6: ElementDataFile 'slice%d.raw 1 2'"), std::string::npos)
      << errorOf([&] { loadVolume(blankNul); });

  // MetaIO divides by the size of an element of a type it does not know (fuzz_volume_mha).
  const std::string untyped = (volumeDir() / "untyped.mha").string();
  std::ofstream(untyped, std::ios::binary) << "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\n"
                                           << "ElementDataFile = LOCAL\nABCDEFGH";
  EXPECT_NE(errorOf([&] { loadVolume(untyped); }).find(":line 4: no ElementType before ElementDataFile"),
            std::string::npos);
  const std::string vector = (volumeDir() / "vector.mha").string();
  std::ofstream(vector, std::ios::binary) << "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\n"
                                          << "ElementType = MET_UCHAR_ARRAY\nElementDataFile = LOCAL\nABCDEFGH";
  EXPECT_NE(errorOf([&] { loadVolume(vector); }).find(":line 4: ElementType = 'MET_UCHAR_ARRAY': expected a scalar"),
            std::string::npos);
}

// A MetaImage whose slices are files named by a pattern loads slice by slice; a pattern naming a
// file that is not there is refused before MetaIO reads (fuzz_volume_mha: a pattern naming no
// file made MetaIO divide by zero, tests/io/regressions/mha_file_pattern_names_no_file_metaio_fpe.mha).
TEST(VolumeFormats, MetaImageFilePatternsNameFilesThatAreThere) {
  const std::filesystem::path dir = volumeDir() / "pattern";
  std::filesystem::create_directories(dir);
  const std::string header = "ObjectType = Image\nNDims = 3\nDimSize = 2 2 3\nElementType = MET_UCHAR\n";
  for (int z = 1; z <= 3; ++z) {
    char name[32];
    std::snprintf(name, sizeof name, "slice%03d.raw", z);
    std::ofstream(dir / name, std::ios::binary) << std::string(4, char('a' + z));
  }
  std::ofstream(dir / "slices.mhd", std::ios::binary) << header << "ElementDataFile = slice%03d.raw 1 3 1\n";
  const ScalarVolume v = loadVolume((dir / "slices.mhd").string());
  EXPECT_EQ(v.dims, Vec3i(2, 2, 3));
  ASSERT_EQ(v.values.size(), 12u);
  EXPECT_EQ(v.values[0], float('b'));
  EXPECT_EQ(v.values[11], float('d'));

  const auto refusal = [&](const std::string& name, const std::string& files) {
    std::ofstream(dir / name, std::ios::binary) << header << "ElementDataFile = " << files << "\n";
    return errorOf([&] { loadVolume((dir / name).string()); });
  };
  // Without STEP, MetaIO takes (LAST - FIRST) / slices: 1 for `1 4`, which reads files 1 to 3.
  std::ofstream(dir / "derived-step.mhd", std::ios::binary) << header << "ElementDataFile = slice%03d.raw 1 4\n";
  EXPECT_EQ(loadVolume((dir / "derived-step.mhd").string()).values, v.values);
  // ...and 0 for `1 3`, by which it divided (a crash).
  EXPECT_NE(refusal("zero-step.mhd", "slice%03d.raw 1 3").find("(LAST - FIRST) / 3 slices = 0"), std::string::npos);
  EXPECT_NE(refusal("no-step.mhd", "slice%03d.raw 1 3 0").find("expected FIRST <= LAST and a positive STEP"),
            std::string::npos);
  // Counting down, MetaIO read no file at all (the samples were whatever memory held).
  EXPECT_NE(refusal("down.mhd", "slice%03d.raw 3 1 -1").find("a positive STEP"), std::string::npos);
  // Fewer files than slices left the last slices unread.
  EXPECT_NE(refusal("short.mhd", "slice%03d.raw 1 2 1").find("names 2 files: expected one for each of the 3 slices"),
            std::string::npos);
  EXPECT_NE(refusal("missing.mhd", "slice%03d.raw 2 4 1")
                .find("line 5: ElementDataFile's pattern names 'slice004.raw', not a file beside the header"),
            std::string::npos);
  // A short slice file left the rest of its slice unread.
  for (int z = 1; z <= 3; ++z) std::ofstream(dir / ("tiny" + std::to_string(z) + ".raw"), std::ios::binary) << (z < 3 ? "abcd" : "c");
  EXPECT_NE(refusal("short-slice.mhd", "tiny%d.raw 1 3 1").find("tiny3.raw:byte 1: file is truncated: expected the 4 bytes of one slice (2 x 2 MET_UCHAR)"),
            std::string::npos);
  // A name with a space is one file to MetaIO: missing, it was not looked for, and ITK allocated
  // the declared volume first (fuzz_volume_mha: 2 GB); present, it loads.
  EXPECT_NE(refusal("spaced.mhd", "no such slices.raw").find("ElementDataFile 'no such slices.raw' is not a file beside the header"),
            std::string::npos);
  std::ofstream(dir / "all slices.raw", std::ios::binary) << "bbbbccccdddd";
  std::ofstream(dir / "spaced-ok.mhd", std::ios::binary) << header << "ElementDataFile = all slices.raw\n";
  EXPECT_EQ(loadVolume((dir / "spaced-ok.mhd").string()).values, v.values);
  // Numbers beyond MetaIO's int are refused before any arithmetic on them could overflow.
  EXPECT_NE(refusal("huge.mhd", "slice%03d.raw -9000000000000000000 9000000000000000000").find("within a 32-bit int"),
            std::string::npos);
  EXPECT_NE(refusal("past-long.mhd", "slice%03d.raw 1 99999999999999999999").find("within a 32-bit int"),
            std::string::npos);
}

// MetaIO ignores zlib's errors and reads the samples after HeaderSize bytes, or as text, without
// checking that they are there: a damaged or cut compressed stream, a data file shorter than its
// HeaderSize plus the samples, or text that runs out, gave whatever memory held or zeros (a
// 1..200 volume read as 0..241). Each is refused; the sound files load the same samples.
TEST(VolumeFormats, MetaImageSamplesAreThereAsMetaIoReadsThem) {
  const std::filesystem::path dir = volumeDir() / "metaio_samples";
  std::filesystem::create_directories(dir);
  std::string samples;
  for (int i = 0; i < 512; ++i) samples.push_back(char(1 + i % 200));
  const auto header = [](const std::string& extra, const std::string& file) {
    return "ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_UCHAR\n" + extra + "ElementDataFile = " + file + "\n";
  };
  const auto load = [&](const std::string& name, const std::string& extra, const std::string& file, const std::string& data) {
    std::ofstream(dir / file, std::ios::binary) << data;
    std::ofstream(dir / name, std::ios::binary) << header(extra, file);
    return (dir / name).string();
  };
  const auto expectSamples = [&](const std::string& path) {
    const ScalarVolume v = loadVolume(path);
    ASSERT_EQ(v.values.size(), 512u) << path;
    for (int i = 0; i < 512; ++i) ASSERT_EQ(v.values[size_t(i)], float(1 + i % 200)) << path << " sample " << i;
  };
  const auto expectRefused = [&](const std::string& path, const std::string& what) {
    const std::string e = errorOf([&] { loadVolume(path); });
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  // Compressed: zlib's stream of the samples, then damaged, cut, or not compressed at all.
  std::vector<unsigned char> packed(compressBound(512));
  uLongf packedSize = uLongf(packed.size());
  ASSERT_EQ(compress(packed.data(), &packedSize, reinterpret_cast<const Bytef*>(samples.data()), 512), Z_OK);
  const std::string stream(reinterpret_cast<const char*>(packed.data()), packedSize);
  expectSamples(load("z.mhd", "CompressedData = True\n", "z.raw", stream));
  expectSamples(load("zcolon.mhd", "CompressedData: True\nCompressedDataSize = " + std::to_string(stream.size()) + "\n",
                     "zcolon.raw", stream));
  std::string damaged = stream;
  damaged[damaged.size() / 2] ^= char(0xff);
  expectRefused(load("zbad.mhd", "CompressedData = True\n", "zbad.raw", damaged), "compressed samples are damaged");
  expectRefused(load("zcut.mhd", "CompressedData = True\n", "zcut.raw", stream.substr(0, stream.size() / 2)),
                "compressed samples are cut short after");
  expectRefused(load("zraw.mhd", "CompressedData = True\n", "zraw.raw", samples), "compressed samples are damaged (incorrect header check)");
  // HeaderSize bytes before the samples in the data file.
  expectSamples(load("skip.mhd", "HeaderSize = 100\n", "skip.raw", std::string(100, 'x') + samples));
  expectRefused(load("skipshort.mhd", "HeaderSize = 100\n", "skipshort.raw", samples),
                "expected 512 bytes of samples after byte 100, the file ends after 412");
  expectSamples(load("end.mhd", "HeaderSize = -1\n", "end.raw", std::string(37, 'x') + samples));
  // BinaryData = False: the samples as text.
  std::string text;
  for (int i = 0; i < 512; ++i) text += std::to_string(1 + i % 200) + (i % 8 == 7 ? "\n" : " ");
  expectSamples(load("text.mhd", "BinaryData = False\n", "text.txt", text));
  expectRefused(load("textshort.mhd", "BinaryData = False\n", "textshort.txt", text.substr(0, text.size() / 2)),
                "of the 512 samples BinaryData = False reads as text");
  expectRefused(load("textbinary.mhd", "BinaryData = False\n", "textbinary.raw", samples), "is not a number");
  // MetaIO takes a BinaryData not starting T, t or 1 for text, and a key after blanks for the
  // key: the samples of each were left unchecked, and a word that was no number read as 0 with
  // every sample after it.
  expectSamples(load("textzero.mhd", "BinaryData = 0\n", "textzero.txt", text));
  std::string junk = text;
  junk.replace(junk.find(" 5 "), 3, " x ");
  expectRefused(load("textno.mhd", "BinaryData = no\n", "textno.txt", junk), "sample 5: 'x' is not a number (BinaryData = no");
  expectRefused(load("textindented.mhd", "  BinaryData = False\n", "textindented.txt", junk), "sample 5: 'x' is not a number");
}

/// A NIfTI-1 header of `dims` samples of `datatype` (bitpix bits each), voxels of 1, the samples
/// at byte 352: the 348 bytes, the 4-byte extension flag, no samples yet.
std::string niftiHeader(int32_t sizeofHdr, const Vec3i& dims, int16_t datatype, int16_t bitpix) {
  std::string nii(352, '\0');
  const auto put = [&](size_t at, auto v) { std::memcpy(&nii[at], &v, sizeof v); };
  put(0, sizeofHdr);
  const int16_t dim[8] = {3, int16_t(dims.x()), int16_t(dims.y()), int16_t(dims.z()), 1, 1, 1, 1};
  std::memcpy(&nii[40], dim, sizeof dim);
  put(70, datatype);
  put(72, bitpix);
  const float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  std::memcpy(&nii[76], pixdim, sizeof pixdim);
  put(108, 352.f);  // vox_offset
  std::memcpy(&nii[344], "n+1", 4);
  return nii;
}

// A NIfTI-1 file of int16 samples 1..200 with scl_slope 2 and scl_inter -1024, as a CT is stored:
// ITK reads it into floats, so its image size is twice the stored one, and the length check took
// that for the file's and refused every such scan as truncated.
TEST(VolumeFormats, RescaledNiftiLoadsItsValues) {
  std::string nii = niftiHeader(348, Vec3i(8, 8, 8), 4, 16);  // int16
  const auto put = [&](size_t at, auto v) { std::memcpy(&nii[at], &v, sizeof v); };
  put(112, 2.f);        // scl_slope
  put(116, -1024.f);    // scl_inter
  for (int i = 0; i < 512; ++i) {
    const int16_t v = int16_t(1 + i % 200);
    nii.append(reinterpret_cast<const char*>(&v), 2);
  }
  for (const bool gz : {false, true}) {
    const std::string path = (volumeDir() / (gz ? "rescaled.nii.gz" : "rescaled.nii")).string();
    if (gz) {
      gzFile f = gzopen(path.c_str(), "wb");
      ASSERT_EQ(gzwrite(f, nii.data(), unsigned(nii.size())), int(nii.size()));
      gzclose(f);
    } else {
      std::ofstream(path, std::ios::binary) << nii;
    }
    const ScalarVolume v = loadVolume(path);
    ASSERT_EQ(v.values.size(), 512u) << path;
    for (int i = 0; i < 512; ++i) ASSERT_EQ(v.values[size_t(i)], 2.f * float(1 + i % 200) - 1024.f) << path << " " << i;
    // One sample short is still refused.
    const std::string cut = (volumeDir() / (gz ? "rescaled_cut.nii.gz" : "rescaled_cut.nii")).string();
    if (gz) {
      gzFile f = gzopen(cut.c_str(), "wb");
      gzwrite(f, nii.data(), unsigned(nii.size() - 2));
      gzclose(f);
    } else {
      std::ofstream(cut, std::ios::binary) << nii.substr(0, nii.size() - 2);
    }
    EXPECT_NE(errorOf([&] { loadVolume(cut); }).find(gz ? "compressed samples end after 1374 of the 1376 bytes"
                                                         : "expected 1024 bytes of samples after byte 352"),
              std::string::npos)
        << errorOf([&] { loadVolume(cut); });
  }
}

// niftilib does not insist on sizeof_hdr = 348: it takes the byte order from dim[0] then. The
// sample check decided it from sizeof_hdr alone, read vox_offset byte-swapped, and left such a
// file's samples unchecked; the header check's byte order now serves both.
TEST(VolumeFormats, NiftiSamplesAreFoundInTheByteOrderNiftilibReads) {
  const std::string nii = niftiHeader(33554780, Vec3i(4, 4, 4), 512, 16);  // sizeof_hdr not 348 either way round; uint16
  const std::string path = (volumeDir() / "odd_sizeof_hdr.nii").string();
  std::ofstream(path, std::ios::binary) << nii << std::string(100, 'x');  // 100 of the 128 bytes
  EXPECT_NE(errorOf([&] { loadVolume(path); }).find("file is truncated: expected 128 bytes of samples after byte 352"),
            std::string::npos);
}

// ITK's NIfTI reader took a cut .nii.gz (the rest of the volume 0), one with damaged deflate data
// or a wrong CRC without a word: the gzip stream must be whole.
TEST(VolumeFormats, GzippedNiftiStreamsAreWhole) {
  const std::string path = (volumeDir() / "whole.nii.gz").string();
  const ScalarVolume v = testVolume(false);
  writeImageVolume(path, v, false);
  expectSame(v, loadVolume(path), false, "whole.nii.gz");
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 100u);
  const auto refusal = [&](const std::string& name, const std::string& content) {
    const std::string damaged = (volumeDir() / name).string();
    std::ofstream(damaged, std::ios::binary) << content;
    return errorOf([&] { loadVolume(damaged); });
  };
  EXPECT_NE(refusal("cut.nii.gz", bytes.substr(0, bytes.size() - 20)).find("compressed samples are cut short after"),
            std::string::npos);
  std::string crc = bytes;
  crc[crc.size() - 6] ^= char(0xff);  // the CRC-32 of the trailer
  const std::string crcError = refusal("crc.nii.gz", crc);
  // (zlib reads a small file's trailer with its header: either check may say it.)
  EXPECT_NE(crcError.find("incorrect data check"), std::string::npos) << crcError;
  std::string early = bytes;
  early[12] ^= char(0x5a);  // inside the deflate data of the header
  EXPECT_NE(refusal("early.nii.gz", early).find("damaged"), std::string::npos);
}

// A VTK header is read as ITK reads it: keywords anywhere in a lower-cased line, empty lines
// skipped, three numbers after a line's first word (fuzz_volume_vtk: `DDIMENSIONS 8 8 8428564` and
// `S scalars float 1` were no keywords to the check, and ITK allocated 2.2 GB for a 155-byte file,
// tests/io/regressions/vtk_keywords_inside_words_alloc.vtk).
TEST(VolumeFormats, VtkHeadersAreReadAsItkReadsThem) {
  const std::string dir = volumeDir().string();
  const auto write = [&](const std::string& name, const std::string& header, const std::string& samples) {
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << "# vtk DataFile Version 3.0\nkinvis test\nASCII\n" << header << samples;
    return path;
  };
  const std::string eight = "1 2 3 4 5 6 7 8\n";
  // Lower case, an empty line, and a LOOKUP_TABLE line: the samples still start after it.
  const ScalarVolume v = loadVolume(write("lower.vtk", "dataset structured_points\n\ndimensions 2 2 2\nspacing 1 1 2\n"
                                                       "point_data 8\nscalars s float\nlookup_table default\n", eight));
  EXPECT_EQ(v.dims, Vec3i(2, 2, 2));
  EXPECT_EQ(v.spacing, Vec3d(1, 1, 2));
  ASSERT_EQ(v.values.size(), 8u);
  EXPECT_EQ(v.values[0], 1.f);
  EXPECT_EQ(v.values[7], 8.f);
  EXPECT_NE(errorOf([&] {
              loadVolume(write("inside.vtk", "DATASET STRUCTURED_POINTS\nDDIMENSIONS 8 8 8428564I1)\nS scalars float 1\n", eight));
            }).find(":line 6: the header declares 5.39428e+08 voxels, more than the"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { loadVolume(write("two.vtk", "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2\nSCALARS s float\n", eight)); })
                .find(":line 5: DIMENSIONS: expected three sizes after the keyword"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              loadVolume(write("spacing.vtk", "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nSPACING 1 1\nSCALARS s float\n", eight));
            }).find(":line 6: SPACING: expected three numbers after the keyword"),
            std::string::npos);
  // ASCII samples that run out or are no numbers were read as zeros from there on, and cell
  // values as point values, the rest unread: each is refused.
  const std::string header = "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\nSCALARS s float\nLOOKUP_TABLE default\n";
  EXPECT_NE(errorOf([&] { loadVolume(write("few.vtk", header, "1 2 3 4 5\n")); })
                .find("holds 5 of the 8 samples ASCII VTK reads as text"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { loadVolume(write("comma.vtk", header, "1 2 3 4,5 6 7 8 9\n")); })
                .find("sample 4: '4,5' is not a number"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              loadVolume(write("cells.vtk", "DATASET STRUCTURED_POINTS\nDIMENSIONS 3 3 3\nCELL_DATA 8\nSCALARS s float\n", eight));
            }).find(":line 6: CELL_DATA: kinvis reads samples at the grid's points"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              loadVolume(write("count.vtk", "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 7\nSCALARS s float\n", eight));
            }).find(":line 6: POINT_DATA: expected 8 samples"),
            std::string::npos);
  EXPECT_EQ(loadVolume(write("exact.vtk", header, "1 2 3 4 5 6 7 8")).values[7], 8.f);
  // The samples follow the attribute's lines, not a keyword in the title (a valid file titled
  // "no lookup_table here" was refused: its samples were looked for after the title).
  const std::string titled = dir + "/titled.vtk";
  std::ofstream(titled, std::ios::binary) << "# vtk DataFile Version 3.0\nno lookup_table, scalars here\nASCII\n" << header << eight;
  EXPECT_EQ(loadVolume(titled).values, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8}));
  // Another dataset was "not a VTK legacy file" under a first line that said it was one, and
  // FIELD arrays without SCALARS "Premature EOF in reading a line".
  EXPECT_NE(errorOf([&] { loadVolume(write("rectilinear.vtk", "DATASET RECTILINEAR_GRID\nDIMENSIONS 2 2 2\n", "")); })
                .find(":line 4: 'dataset rectilinear_grid': kinvis reads VTK volumes of DATASET STRUCTURED_POINTS"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { loadVolume(write("field.vtk", "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\nFIELD f 1\na 1 8 float\n", eight)); })
                .find(":line 9: no SCALARS in the file"),
            std::string::npos);
}

// NrrdIO reads ASCII samples with fscanf("%s") into a 1,024-byte stack buffer: a file of values
// joined by commas aborted the program ("stack smashing detected"). And it reads what it can of
// each word: "7,25" or "7x" was 7, "7.5" in an integer type 7, values past the sizes were ignored.
TEST(VolumeFormats, NrrdAsciiSamplesAreWholeNumbersOfTheType) {
  const std::string dir = volumeDir().string();
  const auto write = [&](const std::string& name, const std::string& type, const std::string& samples,
                         const std::string& encoding = "ascii") {
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << "NRRD0004\ntype: " << type << "\ndimension: 3\nsizes: 2 2 2\nspacings: 1 1 2\n"
                                          << "encoding: " << encoding << "\n\n" << samples;
    return path;
  };
  // Blanks of any kind, a lone comma and commas before a value, '+' and exponents: read as written.
  const ScalarVolume ints = loadVolume(write("ints.nrrd", "short", "1 2\t3\n4\r\n, 5 ,6 +7 -8\n"));
  EXPECT_EQ(ints.values, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, -8}));
  const ScalarVolume floats = loadVolume(write("floats.nrrd", "float", "0.5 1e1 -2.25 3 4 5 6 7.75", "text"));
  EXPECT_EQ(floats.values, (std::vector<float>{0.5f, 10, -2.25f, 3, 4, 5, 6, 7.75f}));
  struct Bad {
    std::string name, type, samples, message;
  };
  std::string joined = "0";
  while (joined.size() <= 1024) joined += ",1";
  const std::vector<Bad> bad = {
      {"joined.nrrd", "float", joined, "sample 1: a word of more than 1024 characters ('0,1,1,1,1,1,1,1,1,1,...')"},
      {"comma.nrrd", "float", "1 2 3 4,5 6 7 8 9", "sample 4: '4,5' is not a number (NrrdIO would read what it can of it)"},
      {"junk.nrrd", "float", "1 2 3 4x 5 6 7 8", "sample 4: '4x' is not a number"},
      {"fraction.nrrd", "uint8", "1 2 3 4.5 5 6 7 8", "sample 4: '4.5' is not a whole number"},
      {"many.nrrd", "uint8", "1 2 3 4 5 6 7 8 9", "sample 9: more values than the 8 samples the header declares"},
      {"few.nrrd", "uint8", "1 2 3 4 5", "holds 5 of the 8 samples its header declares as text"},
  };
  for (const Bad& b : bad) {
    const std::string message = errorOf([&] { loadVolume(write(b.name, b.type, b.samples)); });
    EXPECT_NE(message.find(b.message), std::string::npos) << message;
  }
}

// ITK takes a NRRD's voxel size from spacings or space directions only: a file giving its extent
// by axis mins and maxs alone loaded with voxels of 1, the shape out of proportion.
TEST(VolumeFormats, NrrdExtentByAxisMinsAndMaxsAloneIsRefused) {
  const std::string path = (volumeDir() / "extent.nrrd").string();
  const std::string header = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n";
  std::ofstream(path, std::ios::binary) << header << "axis mins: 0 0 0\naxis maxs: 4 4 8\nencoding: raw\n\n12345678";
  EXPECT_NE(errorOf([&] { loadVolume(path); }).find("line 5: axis mins and maxs without spacings or space directions"),
            std::string::npos);
  std::ofstream(path, std::ios::binary) << header << "spacings: 2 2 4\naxis mins: 0 0 0\naxis maxs: 4 4 8\nencoding: raw\n\n12345678";
  EXPECT_EQ(loadVolume(path).spacing, Vec3d(2, 2, 4));
}

// NrrdIO reads a field's name in any case and in either of its spellings ("datafile", "data
// file"): the sample check looked for one spelling only and refused a detached header written
// "datafile:" as truncated, and "lineskip:" in an ASCII data file had its skipped line read as
// samples; the header check let "axismins:" and "spacedirections:" through unchecked.
TEST(VolumeFormats, NrrdFieldsAreReadInEitherSpellingAndAnyCase) {
  const std::filesystem::path dir = volumeDir() / "nrrd-spellings";
  std::filesystem::create_directories(dir);
  std::string bytes;
  for (int i = 0; i < 8; ++i) bytes.push_back(char(10 * (i + 1)));
  std::ofstream(dir / "d.raw", std::ios::binary) << bytes;
  std::ofstream(dir / "d.txt", std::ios::binary) << "a line to skip\n10 20 30 40 50 60 70 80\n";
  const auto write = [&](const std::string& name, const std::string& fields) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n" << fields << "\n";
    return path;
  };
  const std::vector<float> expected = {10, 20, 30, 40, 50, 60, 70, 80};
  EXPECT_EQ(loadVolume(write("datafile.nhdr", "encoding: raw\ndatafile: d.raw\n")).values, expected);
  EXPECT_EQ(loadVolume(write("upper.nhdr", "Encoding: raw\nDATA FILE: d.raw\n")).values, expected);
  EXPECT_EQ(loadVolume(write("lineskip.nhdr", "encoding: ascii\nlineskip: 1\ndatafile: d.txt\n")).values, expected);
  EXPECT_NE(errorOf([&] { loadVolume(write("axismins.nhdr", "axismins: 0 0 0\naxismaxs: 4 4 8\nencoding: raw\ndatafile: d.raw\n")); })
                .find("line 5: axis mins and maxs without spacings"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              loadVolume(write("huge.nhdr", "space: left-posterior-superior\nspacedirections: (1e300,0,0) (0,1,0) (0,0,1)\n"
                                            "encoding: raw\ndatafile: d.raw\n"));
            }).find("line 6: spacing inf 1 1: expected finite positive spacings"),
            std::string::npos);
}

// NrrdIO quotes a header line it cannot parse in a 1,025-byte buffer: a long key:=value pair is
// not quoted, but NrrdIO reads a line in pieces as C strings, and a ":=" after a NUL was not there
// for it (fuzz_volume_nrrd: a 1,966-byte line aborted the program; then a 1,635-byte one whose
// part before the NUL was short). A NUL in a header line is refused.
TEST(VolumeFormats, NrrdHeaderLinesHoldNoNul) {
  const std::string path = (volumeDir() / "nul.nrrd").string();
  const std::string head = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n";
  std::string line = "space dire: " + std::string(1200, 'x');
  std::ofstream(path, std::ios::binary) << head << line << std::string(1, '\0') << "y:=z\nencoding: raw\n\n12345678";
  EXPECT_NE(errorOf([&] { loadVolume(path); }).find("line 5: a NUL byte at character 1213 of the header line; expected text"),
            std::string::npos);
  std::ofstream(path, std::ios::binary) << head << "note:=" << std::string(1200, 'x') << "\nencoding: raw\n\n12345678";
  EXPECT_EQ(loadVolume(path).values.size(), 8u);  // a long key:=value pair, read whole
  // A field's name before ": " makes the line that field's, whatever ":=" follows (NrrdIO quoted
  // a 2,356-byte `space: …:=…` line).
  std::ofstream(path, std::ios::binary) << head << "space: " << std::string(1200, 'x') << ":=z\nencoding: raw\n\n12345678";
  EXPECT_NE(errorOf([&] { loadVolume(path); }).find("line 5: a header line of 1210 bytes: expected at most 900"), std::string::npos);
}

// NrrdIO explains a failed read as a chain of calls from the outermost in, behind ITK's object
// name and address: the line says the innermost reason alone (a detached header whose data-file
// pattern names 2 files for 3 slices; a slice file that is short).
TEST(VolumeFormats, NrrdReadErrorsSayTheirInnermostReason) {
  const std::filesystem::path dir = volumeDir() / "nrrd-pieces";
  std::filesystem::create_directories(dir);
  for (int z = 1; z <= 3; ++z) std::ofstream(dir / ("s" + std::to_string(z) + ".raw"), std::ios::binary) << (z < 3 ? "abcd" : "c");
  const std::string header = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 3\nencoding: raw\n";
  std::ofstream(dir / "few.nhdr", std::ios::binary) << header << "data file: s%d.raw 1 2 1 2\n\n";
  const std::string few = errorOf([&] { loadVolume((dir / "few.nhdr").string()); });
  EXPECT_NE(few.find("few.nhdr: cannot read the volume: expected 3 filenames (of 2-D pieces) but got 2"), std::string::npos) << few;
  EXPECT_EQ(few.find("itk::ERROR"), std::string::npos) << few;
  EXPECT_EQ(few.find("[nrrd]"), std::string::npos) << few;
  std::ofstream(dir / "short.nhdr", std::ios::binary) << header << "data file: s%d.raw 1 3 1 2\n\n";
  const std::string cut = errorOf([&] { loadVolume((dir / "short.nhdr").string()); });
  EXPECT_NE(cut.find("short.nhdr: cannot read the volume: fread got only 1"), std::string::npos) << cut;
}

TEST(VolumeFormats, BuiltinsAndDispatch) {
  EXPECT_TRUE(isVolumeInput("builtin:orbital"));
  EXPECT_FALSE(isVolumeInput("builtin:torus"));  // the mesh
  EXPECT_FALSE(isVolumeInput("bunny.ply"));
  EXPECT_TRUE(isVolumeInput("CT.NII.GZ"));
  const ScalarVolume v = loadVolume("builtin:sphere-field?n=12");
  EXPECT_EQ(v.dims, Vec3i(12, 12, 12));
  EXPECT_THROW(writeImageVolume((volumeDir() / "x.png").string(), v), InputError);
}

}  // namespace
}  // namespace kinvis
