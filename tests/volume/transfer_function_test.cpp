// Transfer-function text format and the particle transfer function (Sec. IV-D).
#include <gtest/gtest.h>

#include <locale>
#include <sstream>

#include "kinvis/core/classic_numbers.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/rng.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/transfer_function.hpp"

namespace kinvis {
namespace {

TEST(TransferFunction, ParsesRgbaAndInterpolates) {
  const auto tf = TransferFunction::parse("kinvis-tf 1\n# comment\n0 0 0 0 0\n10 1 0.5 0 1  # end\n", "t.tf");
  EXPECT_FALSE(tf.weightsOnly());
  const Vec4f mid = tf.at(5);
  EXPECT_NEAR(mid[0], 0.5f, 1e-6);
  EXPECT_NEAR(mid[1], 0.25f, 1e-6);
  EXPECT_NEAR(mid[3], 0.5f, 1e-6);
  EXPECT_NEAR(tf.at(-3)[3], 0.f, 1e-6);  // clamped
  EXPECT_NEAR(tf.at(30)[3], 1.f, 1e-6);
  const auto again = TransferFunction::parse(tf.toText(), "again");
  EXPECT_NEAR(again.at(7.5)[0], tf.at(7.5)[0], 1e-6);
}

// A host program (Python, ParaView) may set a C++ global locale with a decimal comma and digit
// groups, which every new stream takes; the front ends hold ClassicNumbers for the C library's
// numbers, as here. The text of a transfer function still has C numbers.
TEST(TransferFunction, TextKeepsCNumbersUnderAGermanCxxGlobalLocale) {
  const std::locale before = std::locale::global(std::locale("de_DE.UTF-8"));
  std::ostringstream plain;
  plain << 0.5 << ' ' << 12000;
  std::string text, ptf;
  {
    ClassicNumbers held;
    text = TransferFunction::parse("kinvis-tf 1\n0 0 0 0 0\n12000.5 1 0.5 0 1\n", "t.tf").toText();
    ptf = ParticleTransferFunction({0.25, 12000.5}, {0, 1}).toText();
  }
  std::locale::global(before);
  EXPECT_EQ(plain.str(), "0,5 12.000");  // the locale was in force for a plain stream
  EXPECT_NE(text.find("12000.5 1 0.5 0 1"), std::string::npos) << text;
  EXPECT_NE(ptf.find("0.25 0\n12000.5 1"), std::string::npos) << ptf;
  EXPECT_NEAR(TransferFunction::parse(text, "again").at(6000.25)[1], 0.25f, 1e-6);
}

TEST(TransferFunction, RelativeScalarsResolveOnTheRange) {
  const auto tf = TransferFunction::parse("relative\n0 0\n0.5 1\n1 0\n", "r.tf").resolve(100, 200);
  EXPECT_NEAR(tf.at(150)[3], 1.f, 1e-6);
  EXPECT_NEAR(tf.at(125)[3], 0.5f, 1e-6);
  for (const auto& name : TransferFunction::presetNames())
    EXPECT_TRUE(TransferFunction::preset(name).relative()) << name;
  EXPECT_THROW(TransferFunction::preset("nope"), InputError);
}

std::string errorWhere(const std::string& text) {
  try {
    TransferFunction::parse(text, "bad.tf");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "bad.tf");
    return e.where();
  }
  return "no error";
}

TEST(TransferFunction, ErrorsNameTheLine) {
  EXPECT_EQ(errorWhere("0 0\n1 x\n"), "line 2");
  EXPECT_EQ(errorWhere("0 0\n\n1 1 1\n"), "line 3");        // 3 columns
  EXPECT_EQ(errorWhere("0 0 0 0 0\n1 1\n"), "line 2");      // mixed column counts
  EXPECT_EQ(errorWhere("# c\n5 0\n1 1\n"), "line 3");       // decreasing scalars
  EXPECT_EQ(errorWhere("0 1.5\n"), "line 1");               // weight out of [0, 1]
  EXPECT_EQ(errorWhere("0 0\nrelative\n"), "line 2");       // directive after points
  EXPECT_EQ(errorWhere("# only a comment\n"), "line 1");
  EXPECT_THROW(TransferFunction::load("/nonexistent/file.tf"), InputError);
}

// A TF saved by an editor on Windows: a byte order mark and CRLF line ends. And a binary file
// given for one: its bytes quoted in the message stay one line of text (a NUL had cut the line,
// the closing quote lost, and control bytes went to the terminal).
TEST(TransferFunction, ReadsAFileAsEditorsSaveItAndQuotesBinaryAsText) {
  const TransferFunction tf = TransferFunction::parse("\xEF\xBB\xBFkinvis-tf 1\r\n0 0\r\n1 1\r\n", "bom.tf");
  EXPECT_NEAR(tf.at(0.5)[3], 0.5f, 1e-6);
  try {
    TransferFunction::parse(std::string("\x7f" "ELF\x02\x01\x01\0\0 1\n", 13), "bin.tf");
    FAIL() << "a binary file was read as a TF";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "bin.tf:line 1: expected a finite number, got '?ELF" + std::string(5, '?') + "'");
  }
}

TEST(ParticleTf, IntegralAndBandsOfTwoPeaks) {
  // Two triangles (Fig. 9: two nested level sets), split by a zero-weight point.
  const ParticleTransferFunction ptf({0, 1, 2, 3, 4}, {0, 1, 0, 0.5, 0});
  EXPECT_NEAR(ptf.integral(-10, 10), 1.0 + 0.5, 1e-12);
  EXPECT_NEAR(ptf.integral(0, 0.5), 0.125, 1e-12);
  ASSERT_EQ(ptf.bands().size(), 2u);
  EXPECT_EQ(ptf.bandOf(0.7), 0);
  EXPECT_EQ(ptf.bandOf(3.2), 1);
  EXPECT_EQ(ptf.bandOf(5), -1);
  EXPECT_NEAR(ptf.at(2.5), 0.25, 1e-12);
  EXPECT_EQ(ptf.at(-1), 0);
}

TEST(ParticleTf, SampleInFollowsTheWeight) {
  // Weight w(s) = s on [0, 1]: the CDF is s^2, so the median is 1/sqrt(2).
  const ParticleTransferFunction ptf({0, 1}, {0, 1});
  EXPECT_NEAR(ptf.sampleIn(0, 1, 0.5), std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(ptf.sampleIn(0, 1, 0.25), 0.5, 1e-9);
  // Restricted to [0.5, 1]: CDF (s^2 - 0.25) / 0.75.
  EXPECT_NEAR(ptf.sampleIn(0.5, 1, 0.5), std::sqrt(0.25 + 0.375), 1e-9);
  // A narrow peak is hit from any cell range that contains it.
  const auto narrow = ParticleTransferFunction::narrow({0.3, 0.7}, 1e-5);
  ASSERT_EQ(narrow.bands().size(), 2u);
  Rng rng(1);
  for (int i = 0; i < 100; ++i) EXPECT_NEAR(narrow.sampleIn(0.2, 0.4, rng.uniformDouble()), 0.3, 1e-5);
  const double s = narrow.sampleIn(0.0, 1.0, 0.9);
  EXPECT_NEAR(s, 0.7, 1e-5);
}

}  // namespace
}  // namespace kinvis
