// Default and named views (docs/rendering.md "Views"): where the eye is and which world direction
// is up on screen, for meshes (+Y up), volume files (+Z up) and oriented volumes (LPS, anterior).
#include "kinvis/render/default_view.hpp"

#include <gtest/gtest.h>

#include "kinvis/core/error.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis {
namespace {

const Box3 kBox = [] {
  Box3 b;
  b.extend(Vec3f(-1, -2, -3));
  b.extend(Vec3f(3, 2, 1));
  return b;
}();

// Unit direction from the box centre to the eye, and the world directions of screen right and up.
struct Axes {
  Vec3f toEye, right, up;
};
Axes axesOf(const Camera& camera) {
  const CameraView v = camera.view(400, 300);
  return {(v.eye - kBox.center()).normalized(), v.viewFromWorld.block<1, 3>(0, 0).transpose(),
          v.viewFromWorld.block<1, 3>(1, 0).transpose()};
}

void expectAxes(const Camera& camera, const Vec3f& toEye, const Vec3f& right, const Vec3f& up,
                const std::string& what) {
  const Axes a = axesOf(camera);
  EXPECT_GT(a.toEye.dot(toEye), 0.9999f) << what << ": eye direction " << a.toEye.transpose();
  EXPECT_GT(a.right.dot(right), 0.9999f) << what << ": screen right " << a.right.transpose();
  EXPECT_GT(a.up.dot(up), 0.9999f) << what << ": screen up " << a.up.transpose();
}

Camera named(const std::string& spec, ViewConvention c) {
  return startCamera(kBox, c, 4.0f / 3, spec);
}

TEST(DefaultView, ConventionFollowsTheDataset) {
  ScalarVolume v;
  v.source = "head.nii";
  EXPECT_EQ(viewConventionOf(nullptr), ViewConvention::YUp);
  EXPECT_EQ(viewConventionOf(&v), ViewConvention::ZUp);
  v.oriented = true;
  EXPECT_EQ(viewConventionOf(&v), ViewConvention::Anatomical);
  v.source = "builtin:orbital";  // builtins keep the views the gallery and demo were made with
  EXPECT_EQ(viewConventionOf(&v), ViewConvention::YUp);
  for (ViewConvention c : {ViewConvention::YUp, ViewConvention::ZUp, ViewConvention::Anatomical})
    EXPECT_EQ(parseViewConvention(viewConventionName(c)), c);
  EXPECT_FALSE(parseViewConvention("sideways"));
}

TEST(DefaultView, OrientedVolumesAreSeenFromTheAnteriorWithSuperiorUp) {
  const Camera c = defaultCamera(kBox, ViewConvention::Anatomical, 4.0f / 3);
  // LPS: the eye at -Y (anterior) of the centre, +Z up, the patient's left (+X) on screen right.
  expectAxes(c, Vec3f(0, -1, 0), Vec3f(1, 0, 0), Vec3f(0, 0, 1), "anatomical default");
  EXPECT_TRUE(c.target.isApprox(kBox.center()));
}

TEST(DefaultView, VolumeFilesHaveZUpAndMeshesYUp) {
  const Axes z = axesOf(defaultCamera(kBox, ViewConvention::ZUp, 4.0f / 3));
  EXPECT_GT(z.up.z(), 0.9f);      // the slice axis up (a 20 degree elevation tilts it)
  EXPECT_LT(z.toEye.y(), -0.5f);  // from the front (-Y) ...
  EXPECT_GT(z.toEye.x(), 0.2f);   // ... turned 30 degrees toward +X
  EXPECT_GT(z.toEye.z(), 0.2f);   // and raised
  const Axes y = axesOf(defaultCamera(kBox, ViewConvention::YUp, 4.0f / 3));
  EXPECT_GT(y.up.y(), 0.9f);
  EXPECT_GT(y.toEye.z(), 0.5f);
  EXPECT_GT(y.toEye.x(), 0.2f);
}

TEST(DefaultView, GenericNamesOfMeshes) {
  const auto c = ViewConvention::YUp;
  expectAxes(named("front", c), Vec3f(0, 0, 1), Vec3f(1, 0, 0), Vec3f(0, 1, 0), "mesh front");
  expectAxes(named("back", c), Vec3f(0, 0, -1), Vec3f(-1, 0, 0), Vec3f(0, 1, 0), "mesh back");
  expectAxes(named("left", c), Vec3f(-1, 0, 0), Vec3f(0, 0, 1), Vec3f(0, 1, 0), "mesh left");
  expectAxes(named("right", c), Vec3f(1, 0, 0), Vec3f(0, 0, -1), Vec3f(0, 1, 0), "mesh right");
  // Top and bottom keep screen right = +X, with the front (+Z) at the bottom / top of the image.
  expectAxes(named("top", c), Vec3f(0, 1, 0), Vec3f(1, 0, 0), Vec3f(0, 0, -1), "mesh top");
  expectAxes(named("bottom", c), Vec3f(0, -1, 0), Vec3f(1, 0, 0), Vec3f(0, 0, 1), "mesh bottom");
}

TEST(DefaultView, GenericNamesOfVolumeFiles) {
  const auto c = ViewConvention::ZUp;
  expectAxes(named("front", c), Vec3f(0, -1, 0), Vec3f(1, 0, 0), Vec3f(0, 0, 1), "volume front");
  expectAxes(named("left", c), Vec3f(-1, 0, 0), Vec3f(0, -1, 0), Vec3f(0, 0, 1), "volume left");
  expectAxes(named("top", c), Vec3f(0, 0, 1), Vec3f(1, 0, 0), Vec3f(0, 1, 0), "volume top");
}

TEST(DefaultView, AnatomicalNamesAreThePatients) {
  const auto c = ViewConvention::Anatomical;
  expectAxes(named("anterior", c), Vec3f(0, -1, 0), Vec3f(1, 0, 0), Vec3f(0, 0, 1), "anterior");
  expectAxes(named("posterior", c), Vec3f(0, 1, 0), Vec3f(-1, 0, 0), Vec3f(0, 0, 1), "posterior");
  // Seen from the patient's left (+X in LPS): the anterior (-Y) on screen left, as in Slicer.
  expectAxes(named("left", c), Vec3f(1, 0, 0), Vec3f(0, 1, 0), Vec3f(0, 0, 1), "left");
  expectAxes(named("right", c), Vec3f(-1, 0, 0), Vec3f(0, -1, 0), Vec3f(0, 0, 1), "right");
  // From above, the face (anterior, -Y) at the bottom of the image.
  expectAxes(named("superior", c), Vec3f(0, 0, 1), Vec3f(1, 0, 0), Vec3f(0, 1, 0), "superior");
  expectAxes(named("inferior", c), Vec3f(0, 0, -1), Vec3f(1, 0, 0), Vec3f(0, -1, 0), "inferior");
  expectAxes(named("front", c), Vec3f(0, -1, 0), Vec3f(1, 0, 0), Vec3f(0, 0, 1),
             "front = anterior");
}

TEST(DefaultView, NamesCombineWithKeys) {
  const Camera plain = named("anterior", ViewConvention::Anatomical);
  const Camera c = named("anterior,el=10,dist=1.2", ViewConvention::Anatomical);
  EXPECT_FLOAT_EQ(c.azimuthDeg, 0);
  EXPECT_FLOAT_EQ(c.elevationDeg, 10);
  EXPECT_NEAR(c.distance, 1.2f * plain.distance, 1e-4f * plain.distance);
  const Camera d = named("dist=0.8,left", ViewConvention::YUp);  // a name anywhere in the list
  EXPECT_FLOAT_EQ(d.azimuthDeg, -90);
}

TEST(DefaultView, BadNamesAreInputErrorsOfTheCameraOption) {
  for (const char* spec : {"anterior", "superior,el=5"}) {
    try {
      named(spec, ViewConvention::YUp);
      ADD_FAILURE() << spec << " accepted on a mesh";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "camera");
      EXPECT_NE(std::string(e.what()).find("no orientation"), std::string::npos) << e.what();
    }
  }
  for (const char* spec : {"frnt", "front,back", "az=left"}) {
    try {
      named(spec, ViewConvention::Anatomical);
      ADD_FAILURE() << spec << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "camera") << e.what();
    }
  }
}

}  // namespace
}  // namespace kinvis
