// The study's results CSV (what the page posts and `study analyze` reads).
#include "fuzz_common.hpp"
#include "kinvis/study/answers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  kinvis::fuzz::expectInputErrorOnly([&] { (void)kinvis::parseAnswersCsv(text, "results.csv"); });
  return 0;
}
