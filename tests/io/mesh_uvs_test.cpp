// Texture coordinates from mesh files: kept per face corner while positions are welded.
#include <gtest/gtest.h>

#include "io/mesh_files.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/mesh/atlas.hpp"

namespace kinvis {
namespace {

using namespace testfiles;

// UV of cube corner `v` on quad q: each of the 6 quads gets its own cell of a 3 x 2 grid, corners
// in quad order (0,0) (1,0) (1,1) (0,1) of the cell, shrunk to leave gaps between cells.
Vec2f quadCornerUv(int q, int corner) {
  static const float cu[4] = {0.05f, 0.95f, 0.95f, 0.05f}, cv[4] = {0.05f, 0.05f, 0.95f, 0.95f};
  return Vec2f((float(q % 3) + cu[corner]) / 3.f, (float(q / 3) + cv[corner]) / 2.f);
}

std::string cubeObjWithUvs() {
  std::string s = "o cube\n";
  for (auto& v : kCubeVertices)
    s += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (int q = 0; q < 6; ++q)
    for (int c = 0; c < 4; ++c) {
      const Vec2f uv = quadCornerUv(q, c);
      s += "vt " + std::to_string(uv.x()) + " " + std::to_string(uv.y()) + "\n";
    }
  for (int q = 0; q < 6; ++q) {
    s += "f";
    for (int c = 0; c < 4; ++c) {  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) otherwise
      s += ' ';
      s += std::to_string(kCubeQuads[q][c] + 1);
      s += '/';
      s += std::to_string(q * 4 + c + 1);
    }
    s += "\n";
  }
  return s;
}

TEST(MeshUvs, ObjCornerUvsSurviveWelding) {
  const TriMesh mesh = loadMeshFile(writeFile("cube_uv.obj", cubeObjWithUvs()));
  EXPECT_EQ(mesh.vertexCount(), 8);  // welded positions despite 24 distinct (position, uv) pairs
  ASSERT_EQ(mesh.faceCount(), 12);
  ASSERT_EQ(mesh.cornerUvs.size(), 12u);
  // Every corner's UV is the one the file gave that cube vertex on the quad the face came from.
  for (int32_t f = 0; f < mesh.faceCount(); ++f) {
    const Vec3f n = mesh.faceNormal(f);
    int quad = -1;
    for (int q = 0; q < 6; ++q) {
      const auto& a = kCubeVertices[kCubeQuads[q][0]];
      const auto& b = kCubeVertices[kCubeQuads[q][1]];
      const auto& c = kCubeVertices[kCubeQuads[q][2]];
      const Vec3f qa(a[0], a[1], a[2]), qb(b[0], b[1], b[2]), qc(c[0], c[1], c[2]);
      if ((qb - qa).cross(qc - qa).normalized().dot(n) > 0.99f) quad = q;
    }
    ASSERT_GE(quad, 0);
    for (int k = 0; k < 3; ++k) {
      const Vec3f p = mesh.positions[mesh.triangles[f][k]];
      int corner = -1;
      for (int c = 0; c < 4; ++c) {
        const auto& v = kCubeVertices[kCubeQuads[quad][c]];
        if (Vec3f(v[0], v[1], v[2]) == p) corner = c;
      }
      ASSERT_GE(corner, 0);
      EXPECT_LT((mesh.cornerUvs[f][k] - quadCornerUv(quad, corner)).norm(), 2e-6f)
          << "face " << f << " corner " << k;
    }
  }
  EXPECT_EQ(checkFileUvs(mesh, 256), "");
  const SurfaceAtlas atlas = buildAtlas(mesh, MeshTopology::build(mesh), AtlasOptions{256, 4, 50, true});
  EXPECT_TRUE(atlas.fromFile);
  EXPECT_EQ(atlas.chartCount, 6);
}

TEST(MeshUvs, FilesWithoutUvsHaveNone) {
  EXPECT_TRUE(loadMeshFile(writeFile("cube_nouv.obj", cubeObj())).cornerUvs.empty());
  EXPECT_TRUE(loadMeshFile(writeFile("cube_nouv.stl", cubeStlAscii())).cornerUvs.empty());
}

}  // namespace
}  // namespace kinvis
