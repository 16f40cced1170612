// Error formatting: an InputError reads "source:where: what", the parts it lacks left out, and
// keeps its parts apart; KINVIS_CHECK says where an internal check failed.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "kinvis/core/error.hpp"

namespace kinvis {
namespace {

TEST(InputError, SourceWhereAndWhatMakeOneLine) {
  const InputError e("scan.nrrd", "line 4", "sizes must be positive");
  EXPECT_STREQ(e.what(), "scan.nrrd:line 4: sizes must be positive");
  EXPECT_EQ(e.source(), "scan.nrrd");
  EXPECT_EQ(e.where(), "line 4");
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
}

TEST(InputError, MissingPartsAreLeftOut) {
  EXPECT_STREQ(InputError("--size", "", "expected WIDTHxHEIGHT").what(), "--size: expected WIDTHxHEIGHT");
  EXPECT_STREQ(InputError("", "", "no input given").what(), "no input given");
}

TEST(InputError, IsARuntimeErrorCaughtAsSuch) {
  try {
    throw InputError("a.obj", "line 1", "bad vertex");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "a.obj:line 1: bad vertex");
    return;
  }
  FAIL();
}

TEST(KinvisCheck, PassesSilentlyAndFailsWithFileLineAndCondition) {
  EXPECT_NO_THROW(KINVIS_CHECK(1 + 1 == 2, "arithmetic"));
  try {
    KINVIS_CHECK(2 < 1, "two is not below one");
    FAIL() << "no throw";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("error_test.cpp:"), std::string::npos) << what;
    EXPECT_NE(what.find("internal check failed: 2 < 1: two is not below one"), std::string::npos) << what;
  }
}

TEST(KinvisCheck, IsNotAnInputError) {
  // main() reports the two differently (exit 2 for input, "internal error" otherwise).
  bool input = false, logic = false;
  try {
    KINVIS_CHECK(false, "x");
  } catch (const InputError&) {
    input = true;
  } catch (const std::logic_error&) {
    logic = true;
  }
  EXPECT_FALSE(input);
  EXPECT_TRUE(logic);
}

}  // namespace
}  // namespace kinvis
