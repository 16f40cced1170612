// The gallery's halves: each is set through the library's setter and printed as the `kinvis
// render` command line that repeats it; that line, parsed by the real `render` command, must
// give the same typed settings.
#ifdef KINVIS_HAVE_RENDER
#include <gtest/gtest.h>

#include "gallery_clips.hpp"
#include "support/job_settings.hpp"

namespace kinvis::app {
namespace {

// The words of a half's printed command after `kinvis render`, without the trailing note.
std::vector<std::string> renderArguments(const std::string& command) {
  std::vector<std::string> words = test::shellWords(command.substr(0, command.find("  (")));
  EXPECT_GE(words.size(), 3u) << command;
  EXPECT_EQ(words[0], "kinvis");
  EXPECT_EQ(words[1], "render");
  return {words.begin() + 2, words.end()};
}

TEST(GalleryHalves, EachHalfIsTheCommandLineItPrints) {
  const GallerySettings g{1234, 7, 33, 200, 160};
  int halves = 0;
  for (const GalleryClip& clip : galleryClips()) {
    for (const GalleryHalf* half : {&clip.left, &clip.right}) {
      const std::string command = galleryHalfCommand(*half, g);
      const JobOptions parsed = test::renderCommandOptions(renderArguments(command));
      EXPECT_EQ(test::settingsJson(galleryHalfOptions(*half, g)).dump(1),
                test::settingsJson(parsed).dump(1))
          << clip.name << ": " << command;
      EXPECT_EQ(command.find("-o HALF.mp4") != std::string::npos, true) << command;
      EXPECT_EQ(command.find("without its particles") != std::string::npos, !half->particles)
          << command;
      ++halves;
    }
  }
  EXPECT_EQ(halves, int(2 * galleryClips().size()));
}

// What the setter makes of one half, field by field: the gallery's own settings, direction
// colouring, and the half's options.
TEST(GalleryHalves, TheWaterHalfHasItsRulesViewAndSize) {
  const GalleryClip* water = nullptr;
  for (const GalleryClip& clip : galleryClips())
    if (clip.name == "water") water = &clip;
  ASSERT_NE(water, nullptr);
  const JobOptions o = galleryHalfOptions(water->right, GallerySettings{1234, 7, 33, 200, 160});
  EXPECT_EQ(o.input, "builtin:sphere");
  EXPECT_EQ(o.simulation.options.particles, 1234u);
  EXPECT_EQ(o.simulation.options.seed, 7u);
  EXPECT_EQ(o.frames, 33);
  EXPECT_EQ(o.render.width, 200);
  EXPECT_EQ(o.render.height, 160);
  EXPECT_EQ(o.render.camera, "dist=0.72");
  EXPECT_EQ(o.render.style.colorModes, uint32_t(kColorDirection));
  EXPECT_EQ(o.simulation.rules.enabled, (std::vector<std::string>{"pcd", "prefer"}));
  ASSERT_TRUE(o.simulation.rules.prefer && o.simulation.rules.prefer->direction);
  EXPECT_EQ(*o.simulation.rules.prefer->direction, Vec3f(0, -1, 0));
  EXPECT_EQ(o.simulation.rules.prefer->k, 0.06f);
  const std::string command =
      galleryHalfCommand(water->right, GallerySettings{1234, 7, 33, 200, 160});
  EXPECT_EQ(
      command,
      "kinvis render builtin:sphere --color direction --camera dist=0.72 --rules pcd,prefer "
      "--prefer 0,-1,0:0.06 --particles 1234 --seed 7 --frames 33 --size 200x160 -o HALF.mp4");
}

}  // namespace
}  // namespace kinvis::app
#endif  // KINVIS_HAVE_RENDER
