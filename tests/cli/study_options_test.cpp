// `study generate`'s appearance options are the schema's rows, as `render` has them: the same
// words give the same typed fields, and a bad value gives the same one line.
#ifdef KINVIS_HAVE_RENDER
#include <gtest/gtest.h>

#include "cmd_study.hpp"
#include "support/job_settings.hpp"

namespace kinvis::app {
namespace {

// The options `study generate`'s appearance words parse into.
JobOptions studyOptions(const std::vector<std::string>& args) {
  CLI::App command;
  JobOptions options;
  addStudyAppearanceOptions(command, options);
  std::vector<std::string> argv(args.rbegin(), args.rend());  // CLI11 takes the arguments last first
  command.parse(argv);
  return options;
}

JobOptions renderOptions(std::vector<std::string> args) {
  args.insert(args.begin(), {"builtin:sphere", "-o", "out.png"});
  return test::renderCommandOptions(args);
}

// The line `kinvis` prints for the error `parse` throws ("" when it throws none).
template <class Parse>
std::string errorLine(Parse parse) {
  try {
    parse();
  } catch (const CLI::ParseError& e) {
    return e.what();
  } catch (const InputError& e) {
    return commandLineMessage(e);
  }
  return "";
}

// One value for every appearance option, none of them its default.
const std::vector<std::vector<std::string>> kGiven = {
    {"--color", "direction+view"}, {"--particle-color", "0.2,0.4,0.6"},
    {"--shape", "disc"},           {"--particle-size", "7.5"},
    {"--background", "#102030"},   {"--surface-color", "grey"},
    {"--gooch"}};

TEST(StudyGenerateOptions, AppearanceWordsGiveTheFieldsRenderSets) {
  // Every appearance option has a case here.
  for (const std::string& name : studyAppearanceOptions()) {
    const std::string spelling = commandLineSpelling(name);
    EXPECT_TRUE(std::any_of(kGiven.begin(), kGiven.end(), [&](const auto& w) { return w[0] == spelling; }))
        << spelling;
  }
  std::vector<std::string> all;
  for (const auto& words : kGiven) {
    all.insert(all.end(), words.begin(), words.end());
    const JobOptions study = studyOptions(words), render = renderOptions(words);
    const auto s = test::settingsJson(study), r = test::settingsJson(render);
    if (words[0] != "--particle-size") {  // the study's default size is its own (3 px)
      EXPECT_EQ(s["style"].dump(), r["style"].dump()) << words[0];
    }
    EXPECT_EQ(s["scene"].dump(), r["scene"].dump()) << words[0];
  }
  const JobOptions study = studyOptions(all), render = renderOptions(all);
  EXPECT_EQ(test::settingsJson(study)["style"].dump(), test::settingsJson(render)["style"].dump());
  EXPECT_EQ(test::settingsJson(study)["scene"].dump(), test::settingsJson(render)["scene"].dump());
  // The words were read, not left at the defaults.
  EXPECT_FLOAT_EQ(study.render.style.sizePixels, 7.5f);
  EXPECT_EQ(study.render.style.shape, ParticleShape::Disc);
  EXPECT_EQ(study.render.style.colorModes, kColorDirection | kColorView);
  EXPECT_TRUE(study.render.scene.surface.gooch);
  EXPECT_FLOAT_EQ(study.render.scene.background.x(), float(0x10) / 255);
}

TEST(StudyGenerateOptions, ABadAppearanceValueGivesRendersOneLine) {
  const std::vector<std::vector<std::string>> bad = {
      {"--particle-size", "500"}, {"--particle-size", "big"}, {"--shape", "blob"},
      {"--color", "warm"},        {"--particle-color", "nope"}, {"--background", "#zz"},
      {"--surface-color", "1,2"}};
  for (const auto& words : bad) {
    const std::string study = errorLine([&] { studyOptions(words); });
    EXPECT_NE(study, "") << words[0];
    EXPECT_EQ(study.find('\n'), std::string::npos) << study;
    EXPECT_NE(study.find(words[0]), std::string::npos) << study;
    EXPECT_EQ(study, errorLine([&] { renderOptions(words); })) << words[0];
  }
}

}  // namespace
}  // namespace kinvis::app
#endif  // KINVIS_HAVE_RENDER
