// Numbers read and written under ClassicNumbers use a decimal point even when the process runs
// in a locale whose radix is a comma (as a Python program or ParaView may set), and only for the
// thread that holds it, only while it holds it.
#include <gtest/gtest.h>
#include <langinfo.h>

#include <clocale>
#include <cstdio>
#include <cstdlib>
#include <locale>
#include <sstream>
#include <string>
#include <thread>

#include "kinvis/core/classic_numbers.hpp"

namespace kinvis {
namespace {

/// Sets the process's locale to German for one test; scripts/install-deps generates it.
class GermanProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NE(std::setlocale(LC_ALL, "de_DE.UTF-8"), nullptr)
        << "the de_DE.UTF-8 locale is missing: scripts/install-deps generates it";
  }
  void TearDown() override { std::setlocale(LC_ALL, "C"); }
};

std::string printed(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

double read(const char* text) { return std::strtod(text, nullptr); }

TEST_F(GermanProcess, NumbersUseADecimalPointWhileHeld) {
  // The process locale does change how the C library reads and writes numbers ...
  ASSERT_EQ(printed(0.5), "0,5");
  ASSERT_EQ(read("0.5"), 0.0);
  {
    ClassicNumbers classic;
    EXPECT_EQ(printed(0.5), "0.5");
    EXPECT_EQ(read("0.5"), 0.5);
    EXPECT_EQ(read("0,5"), 0.0);
    double a = 0, b = 0;
    EXPECT_EQ(std::sscanf("SPACING 0.25 1.5", "%*s %lf %lf", &a, &b), 2);
    EXPECT_EQ(a, 0.25);
    EXPECT_EQ(b, 1.5);
    EXPECT_STREQ(nl_langinfo(THOUSEP), "");
    // ... and the thread keeps every other category of the process's locale.
    EXPECT_STREQ(nl_langinfo(CODESET), "UTF-8");
  }
  // Afterwards the thread has the process's locale again.
  EXPECT_EQ(printed(0.5), "0,5");
  EXPECT_EQ(read("0,5"), 0.5);
}

TEST_F(GermanProcess, NestedGuardsRestoreInOrder) {
  {
    ClassicNumbers outer;
    {
      ClassicNumbers inner;
      EXPECT_EQ(printed(1.25), "1.25");
    }
    EXPECT_EQ(printed(1.25), "1.25");
  }
  EXPECT_EQ(printed(1.25), "1,25");
}

TEST_F(GermanProcess, OtherThreadsKeepTheProcessLocale) {
  ClassicNumbers classic;
  std::string there;
  std::thread([&] { there = printed(0.5); }).join();
  EXPECT_EQ(there, "0,5");
  EXPECT_EQ(printed(0.5), "0.5");
  std::thread([&] {
    ClassicNumbers own;
    there = printed(0.5);
  }).join();
  EXPECT_EQ(there, "0.5");
}

TEST_F(GermanProcess, TheProcessLocaleALibrarySetsIsPutBack) {
  {
    ClassicNumbers classic;
    // What ITK's VTK reader does: the C++ global locale, and with it the whole process, to "C".
    const std::locale before = std::locale::global(std::locale::classic());
    std::locale::global(before);
    ASSERT_STREQ(std::setlocale(LC_ALL, nullptr), "C");
    EXPECT_EQ(printed(0.5), "0.5");
  }
  EXPECT_STREQ(std::setlocale(LC_ALL, nullptr), "de_DE.UTF-8");
  EXPECT_EQ(printed(0.5), "0,5");
}

TEST(ClassicStreams, KeepCNumbersUnderAGermanCxxGlobalLocale) {
  const std::locale before = std::locale::global(std::locale("de_DE.UTF-8"));
  std::ostringstream plain;
  plain << 0.5 << ' ' << 12000;
  ClassicOStream classic;
  classic << 0.5 << ' ' << 12000;
  ClassicIStream in("0.25 12000");
  double fraction = 0;
  int count = 0;
  in >> fraction >> count;
  std::locale::global(before);
  EXPECT_EQ(plain.str(), "0,5 12.000");  // the global locale reaches every plain stream ...
  EXPECT_EQ(classic.str(), "0.5 12000");  // ... but not these
  EXPECT_EQ(fraction, 0.25);
  EXPECT_EQ(count, 12000);
}

TEST(ClassicNumbers, ChangesNothingInTheCLocale) {
  ASSERT_STREQ(nl_langinfo(RADIXCHAR), ".");
  const locale_t before = uselocale(nullptr);
  {
    ClassicNumbers classic;
    EXPECT_EQ(uselocale(nullptr), before);
    EXPECT_EQ(printed(0.5), "0.5");
  }
  EXPECT_EQ(uselocale(nullptr), before);
}

}  // namespace
}  // namespace kinvis
