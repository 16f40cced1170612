// Samples read in the other byte order than they were written: a raw scan from a big-endian
// machine read with the default --endian little, a VTK legacy file written little-endian. They
// loaded without a word as noise over the type's whole range (a CT's -1000..1200 as
// -32768..32512). Now one warning names the file and what to change; sound files, label maps and
// 8-bit scans give none.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "io/mesh_files.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/volume/byte_order.hpp"
#include "support/user_volumes.hpp"

namespace kinvis {
namespace {

using testfiles::writeFile;

/// The warnings logged while `run` runs.
std::vector<std::string> warningsOf(const std::function<void()>& run) {
  std::vector<std::string> warnings;
  struct Restore {
    log::Sink previous;
    ~Restore() { log::setSink(previous); }
  } restore{log::setSink([&](log::Level level, const std::string& m) {
    if (level == log::Level::Warning) warnings.push_back(m);
  })};
  run();
  return warnings;
}

/// The samples as `T` (rounded), each stored in big- or little-endian byte order.
template <class T>
std::string stored(const std::vector<float>& values, bool big) {
  std::string bytes;
  for (float v : values) {
    const T t = std::is_integral_v<T> ? T(std::lround(v)) : T(v);
    char b[sizeof(T)];
    std::memcpy(b, &t, sizeof(T));
    if (big == (std::endian::native == std::endian::little)) std::reverse(b, b + sizeof(T));
    bytes.append(b, sizeof(T));
  }
  return bytes;
}

RawVolumeOptions raw(const ScalarVolume& v, RawSampleType type, bool big) {
  RawVolumeOptions r;
  r.dims = v.dims;
  r.type = type;
  r.bigEndian = big;
  return r;
}

TEST(VolumeByteOrder, A16BitScanReadInTheWrongOrderIsNamedAndInTheRightOneIsNot) {
  const ScalarVolume ct = test::ctShell().volume;  // -1000 air, 40 tissue, 1200 bone, noise 20
  const std::string big = writeFile("ct_be.raw", stored<int16_t>(ct.values, true));
  std::vector<std::string> w = warningsOf([&] { loadVolume(big, raw(ct, RawSampleType::I16, false)); });
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("ct_be.raw: the int16 samples look byte-swapped"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("was it written big-endian (endian big)?"), std::string::npos) << w[0];
  // Read as written: no warning, and the samples are the scan's.
  ScalarVolume read;
  EXPECT_TRUE(warningsOf([&] { read = loadVolume(big, raw(ct, RawSampleType::I16, true)); }).empty());
  for (size_t i = 0; i < ct.values.size(); ++i) ASSERT_EQ(read.values[i], std::round(ct.values[i])) << i;
  const std::optional<ByteOrderEvidence> e = byteOrderEvidence(read);
  ASSERT_TRUE(e.has_value());
  EXPECT_GT(e->asRead, 0.9);
  EXPECT_LT(e->swapped, 0.5);
  // The same for 32-bit integers, and a little-endian file read as big-endian.
  const std::string little = writeFile("ct_le.raw", stored<int32_t>(ct.values, false));
  w = warningsOf([&] { loadVolume(little, raw(ct, RawSampleType::I32, true)); });
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("the int32 samples look byte-swapped"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("(endian little)?"), std::string::npos) << w[0];
  EXPECT_TRUE(warningsOf([&] { loadVolume(little, raw(ct, RawSampleType::I32, false)); }).empty());
  // The command line says it in its own spelling, on one line, and goes on.
  const test::RunResult r = test::kinvis("info '" + big + "' --dims 48,48,48 --type i16");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("kinvis: warning: " + big + ": the int16 samples look byte-swapped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(--endian big)?\n"), std::string::npos) << r.output;
}

TEST(VolumeByteOrder, FloatSamplesInTheWrongOrderAreNamedWhereTheyAreRefused) {
  // The CT in float32, big-endian, read as little-endian: some samples are NaN, which is refused;
  // the message says why they are.
  const ScalarVolume ct = test::ctShell().volume;
  const std::string big = writeFile("ct_f32_be.raw", stored<float>(ct.values, true));
  try {
    loadVolume(big, raw(ct, RawSampleType::F32, false));
    FAIL() << "read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected finite values, found NaN; the float32 samples look byte-swapped"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(warningsOf([&] { loadVolume(big, raw(ct, RawSampleType::F32, true)); }).empty());
}

TEST(VolumeByteOrder, AVtkFileWrittenLittleEndianIsNamed) {
  const ScalarVolume ct = test::ctShell().volume;
  const Vec3i d = ct.dims;
  const std::string header = "# vtk DataFile Version 3.0\nct\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS " +
                             std::to_string(d.x()) + " " + std::to_string(d.y()) + " " + std::to_string(d.z()) +
                             "\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA " + std::to_string(ct.voxelCount()) +
                             "\nSCALARS ct short 1\nLOOKUP_TABLE default\n";
  const std::string little = writeFile("ct_le.vtk", header + stored<int16_t>(ct.values, false));
  const std::vector<std::string> w = warningsOf([&] { loadVolume(little); });
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("VTK legacy binary files are big-endian"), std::string::npos) << w[0];
  const std::string big = writeFile("ct_be.vtk", header + stored<int16_t>(ct.values, true));  // as VTK writes it
  ScalarVolume read;
  EXPECT_TRUE(warningsOf([&] { read = loadVolume(big); }).empty());
  EXPECT_EQ(read.valueRange().first, std::round(*std::min_element(ct.values.begin(), ct.values.end())));
}

TEST(VolumeByteOrder, LabelMapsNoiseAndByteSamplesGiveNoWarning) {
  // A label map of 0 and 1 as uint16 in the wrong order reads as 0 and 256: the same picture,
  // which cannot be told from the right one and is not warned about.
  const ScalarVolume labels = test::labelMap().volume;
  const std::string big = writeFile("labels_be.raw", stored<uint16_t>(labels.values, true));
  EXPECT_TRUE(warningsOf([&] { loadVolume(big, raw(labels, RawSampleType::U16, false)); }).empty());
  // Noise is no smoother in either order.
  ScalarVolume noise = labels;
  std::mt19937 rng(5);
  for (float& v : noise.values) v = float(rng() % 65536);
  const std::string noisy = writeFile("noise.raw", stored<uint16_t>(noise.values, false));
  EXPECT_TRUE(warningsOf([&] { loadVolume(noisy, raw(noise, RawSampleType::U16, false)); }).empty());
  // Bytes have no order; the MRI-like head is 8-bit.
  ScalarVolume head = test::mriHead().volume;
  head.storedType = "uint8";
  EXPECT_FALSE(byteOrderEvidence(head).has_value());
}

}  // namespace
}  // namespace kinvis
