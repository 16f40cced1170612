// The file's UVs: used when valid, rejected with a reason otherwise (and an atlas generated), kept
// in step with the faces by cleanMesh; the seam-split mesh for drawing.
#include <gtest/gtest.h>

#include "kinvis/mesh/atlas.hpp"
#include "mesh/atlas_test_meshes.hpp"

namespace kinvis {
namespace {

using test::atlasOf;
using test::planeWithUvs;

AtlasOptions sized(int size) {
  AtlasOptions o;
  o.size = size;
  return o;
}

TEST(AtlasFileUvs, ValidUvsAreUsedAsTheyAre) {
  const TriMesh mesh = planeWithUvs(8);
  EXPECT_EQ(checkFileUvs(mesh, 256), "");
  const SurfaceAtlas atlas = atlasOf(mesh, sized(256));
  EXPECT_TRUE(atlas.fromFile);
  EXPECT_EQ(atlas.chartCount, 1);
  for (int32_t f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(atlas.uv[f][k].isApprox(mesh.cornerUvs[f][k] * 256.f, 1e-6f));
  EXPECT_NEAR(atlas.fill, 1.0, 1e-6);
  EXPECT_NEAR(atlas.texelsPerWorld, 256.0, 1e-3);  // unit square over 256^2 texels
  AtlasOptions ignore = sized(256);
  ignore.useFileUvs = false;
  EXPECT_FALSE(atlasOf(mesh, ignore).fromFile);
}

TEST(AtlasFileUvs, SeamsInTheFileMakeSeparateCharts) {
  TriMesh mesh = planeWithUvs(4);
  // Move the right half of the UV square right by a gap: the column of faces with x > 0.5 becomes
  // its own island.
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    const auto& t = mesh.triangles[f];
    const float cx = (mesh.positions[t[0]].x() + mesh.positions[t[1]].x() + mesh.positions[t[2]].x()) / 3;
    for (auto& uv : mesh.cornerUvs[f]) uv.x() = cx > 0.5f ? 0.55f + uv.x() * 0.45f : uv.x() * 0.45f;
  }
  EXPECT_EQ(checkFileUvs(mesh, 128), "");
  EXPECT_EQ(atlasOf(mesh, sized(128)).chartCount, 2);
}

TEST(AtlasFileUvs, InvalidUvsAreRejectedWithAReasonAndAnAtlasIsGenerated) {
  const TriMesh good = planeWithUvs(4);
  TriMesh none = good;
  none.cornerUvs.clear();
  EXPECT_NE(checkFileUvs(none, 64).find("no texture coordinates"), std::string::npos);

  TriMesh tiled = good;
  tiled.cornerUvs[3][1] = Vec2f(1.5f, 0.2f);
  EXPECT_NE(checkFileUvs(tiled, 64).find("outside [0,1]"), std::string::npos);

  TriMesh flat = good;
  flat.cornerUvs[5] = {Vec2f(0.2f, 0.2f), Vec2f(0.4f, 0.4f), Vec2f(0.6f, 0.6f)};
  EXPECT_NE(checkFileUvs(flat, 64).find("zero-area"), std::string::npos);

  TriMesh shared = good;  // every face mapped onto the same UV triangle (a shared island)
  for (auto& uv : shared.cornerUvs) uv = {Vec2f(0.1f, 0.1f), Vec2f(0.9f, 0.1f), Vec2f(0.9f, 0.9f)};
  EXPECT_NE(checkFileUvs(shared, 64).find("overlap"), std::string::npos);

  TriMesh nan = good;
  nan.cornerUvs[0][0].x() = std::nanf("");
  EXPECT_NE(checkFileUvs(nan, 64).find("non-finite"), std::string::npos);

  for (const TriMesh* bad : {&tiled, &flat, &shared, &nan}) {
    const SurfaceAtlas atlas = atlasOf(*bad, sized(64));
    EXPECT_FALSE(atlas.fromFile);
    EXPECT_EQ(rasterizeAtlas(*bad, atlas).facesWithoutTexels, 0);
  }
}

TEST(AtlasFileUvs, CleanMeshDropsTheUvsOfDroppedFaces) {
  TriMesh mesh = planeWithUvs(2);
  const size_t before = mesh.triangles.size();
  mesh.triangles.insert(mesh.triangles.begin() + 1, {0, 0, 1});  // degenerate: repeated index
  mesh.cornerUvs.insert(mesh.cornerUvs.begin() + 1, {Vec2f(9, 9), Vec2f(9, 9), Vec2f(9, 9)});
  const std::vector<std::array<Vec2f, 3>> expected = planeWithUvs(2).cornerUvs;
  const CleanReport report = cleanMesh(mesh);
  EXPECT_EQ(report.droppedDegenerate, 1);
  ASSERT_EQ(mesh.triangles.size(), before);
  ASSERT_EQ(mesh.cornerUvs.size(), before);
  for (size_t f = 0; f < before; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(mesh.cornerUvs[f][k], expected[f][k]);
}

TEST(AtlasMeshForDrawing, SplitsVerticesOnlyAtSeamsAndKeepsSmoothNormals) {
  const TriMesh mesh = test::make("builtin:sphere?n=10");
  const SurfaceAtlas atlas = atlasOf(mesh, sized(512));
  const AtlasMesh drawn = makeAtlasMesh(mesh, atlas);
  ASSERT_EQ(drawn.triangles.size(), mesh.triangles.size());
  ASSERT_EQ(drawn.positions.size(), drawn.uv.size());
  ASSERT_EQ(drawn.positions.size(), drawn.normals.size());
  EXPECT_GT(drawn.positions.size(), mesh.positions.size());       // seams split vertices
  EXPECT_LT(drawn.positions.size(), 2 * mesh.positions.size());   // but only along seams
  for (int32_t f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t v = drawn.triangles[f][k];
      EXPECT_EQ(drawn.positions[v], mesh.positions[mesh.triangles[f][k]]);
      EXPECT_TRUE(drawn.uv[v].isApprox(atlas.uv[f][k] / float(atlas.size), 1e-6f));
      EXPECT_NEAR(drawn.normals[v].norm(), 1.f, 1e-5);
      EXPECT_GT(drawn.normals[v].dot(mesh.faceNormal(f)), 0.8f);
    }
  // Copies of one source vertex share its normal: no shading seam.
  std::vector<int32_t> firstCopy(mesh.positions.size(), -1);
  for (int32_t f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      int32_t& first = firstCopy[mesh.triangles[f][k]];
      const int32_t v = drawn.triangles[f][k];
      if (first < 0) first = v;
      EXPECT_EQ(drawn.normals[v], drawn.normals[first]);
    }
}

}  // namespace
}  // namespace kinvis
