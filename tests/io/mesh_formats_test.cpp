// Reading a unit cube from every supported mesh format: welded counts, closedness, orientation.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "io/mesh_files.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/mesh/mesh_info.hpp"
#include "kinvis/mesh/topology.hpp"

namespace kinvis {
namespace {

using namespace testfiles;

double signedVolume(const TriMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.positions[t[0]].cast<double>().dot(
        m.positions[t[1]].cast<double>().cross(m.positions[t[2]].cast<double>()));
  return v / 6;
}

// The cube must come back as 8 welded corners, 12 triangles, closed, outward, area 6, volume 1.
void expectCube(const TriMesh& mesh) {
  EXPECT_EQ(mesh.vertexCount(), 8);
  EXPECT_EQ(mesh.faceCount(), 12);
  const MeshTopology topo = MeshTopology::build(mesh);
  EXPECT_EQ(topo.boundaryEdges, 0);
  EXPECT_EQ(topo.nonManifoldEdges, 0);
  EXPECT_EQ(topo.componentCount, 1);
  EXPECT_NEAR(mesh.area(), 6.0, 1e-5);
  EXPECT_NEAR(signedVolume(mesh), 1.0, 1e-5);
  EXPECT_NEAR(mesh.bounds().diagonal(), std::sqrt(3.0), 1e-5);
}

TEST(MeshFormats, ObjQuadsAreTriangulated) { expectCube(loadMeshFile(writeFile("cube.obj", cubeObj()))); }

TEST(MeshFormats, OffQuadsAreTriangulated) { expectCube(loadMeshFile(writeFile("cube.off", cubeOff()))); }

TEST(MeshFormats, PlyAscii) { expectCube(loadMeshFile(writeFile("cube_ascii.ply", cubePlyAscii()))); }

TEST(MeshFormats, PlyBinaryLittleEndian) {
  expectCube(loadMeshFile(writeFile("cube_le.ply", cubePlyBinary(false))));
}

TEST(MeshFormats, PlyBinaryBigEndian) {
  expectCube(loadMeshFile(writeFile("cube_be.ply", cubePlyBinary(true))));
}

// assimp drops a '\n' that begins a binary body (as if the header had ended "\r\n"): a body
// whose first byte is 0x0a was read one byte off, its faces garbage (fuzz_mesh_ply: assimp's
// triangulation asserted). Here the first vertex's x is 1.4e-44 (little-endian: its low byte)
// or 6.2e-33 (big-endian: its high byte), with the header ended "\n" and "\r\n".
TEST(MeshFormats, PlyBinaryBodyStartingWithALineFeedByte) {
  for (const bool big : {false, true})
    for (const bool crlf : {false, true}) {
      std::string bytes = cubePlyBinary(big);
      const size_t body = bytes.find("end_header\n") + 11;
      bytes[body] = '\n';
      if (crlf) bytes.insert(body - 1, 1, '\r');
      const TriMesh mesh = loadMeshFile(writeFile("cube_lf.ply", bytes));
      SCOPED_TRACE(std::string(big ? "big" : "little") + (crlf ? ", CRLF" : ", LF"));
      expectCube(mesh);
      // The vertex is read as written: x a tiny positive number, not 0 or the next byte's.
      const float x = mesh.positions[size_t(mesh.vertexOfFileVertex[0])].x();
      EXPECT_EQ(x, std::bit_cast<float>(big ? uint32_t(0x0a000000) : uint32_t(0x0a)));
    }
}

TEST(MeshFormats, StlAsciiIsWelded) {
  expectCube(loadMeshFile(writeFile("cube_ascii.stl", cubeStlAscii())));
}

TEST(MeshFormats, StlBinaryIsWelded) { expectCube(loadMeshFile(writeFile("cube_bin.stl", cubeStlBinary()))); }

TEST(MeshFormats, StlBinaryWhoseHeaderStartsWithSolid) {
  std::string bytes = cubeStlBinary();
  bytes.replace(0, 6, "solid ");
  expectCube(loadMeshFile(writeFile("cube_solid_bin.stl", bytes)));
}

TEST(MeshFormats, UpperCaseExtension) { expectCube(loadMeshFile(writeFile("CUBE2.OBJ", cubeObj()))); }

// Two instances: translated by (5,0,0), and scaled by 2 under a parent translated by (0,0,-10).
void expectTwoCubes(const TriMesh& mesh) {
  EXPECT_EQ(mesh.vertexCount(), 16);
  EXPECT_EQ(mesh.faceCount(), 24);
  const MeshTopology topo = MeshTopology::build(mesh);
  EXPECT_EQ(topo.boundaryEdges, 0);
  EXPECT_EQ(topo.componentCount, 2);
  EXPECT_NEAR(mesh.area(), 6.0 + 24.0, 1e-4);
  EXPECT_NEAR(signedVolume(mesh), 1.0 + 8.0, 1e-4);
  const Box3 box = mesh.bounds();
  EXPECT_NEAR(box.lo.x(), 0.f, 1e-6);
  EXPECT_NEAR(box.hi.x(), 6.f, 1e-6);
  EXPECT_NEAR(box.lo.z(), -10.f, 1e-6);
  EXPECT_NEAR(box.hi.z(), 1.f, 1e-6);
}

TEST(MeshFormats, GltfEmbeddedBufferWithNodeTransforms) {
  expectTwoCubes(loadMeshFile(writeFile("cubes.gltf", cubeGltf())));
}

TEST(MeshFormats, GlbWithNodeTransforms) { expectTwoCubes(loadMeshFile(writeFile("cubes.glb", cubeGlb()))); }

TEST(MeshFormats, PointsAndLinesAreIgnored) {
  const std::string obj = cubeObj() + "v 3 3 3\nv 4 4 4\nl 9 10\np 9\n";
  expectCube(loadMeshFile(writeFile("cube_lines.obj", obj)));
}

TEST(MeshFormats, DegenerateTrianglesAreDropped) {
  // A zero-area sliver on the bottom edge and a triangle with a repeated corner.
  const std::string obj = cubeObj() + "v 0.5 0 0\nf 1 9 2\nf 1 1 2\n";
  expectCube(loadMeshFile(writeFile("cube_degenerate.obj", obj)));
}

TEST(MeshFormats, LoadMeshDispatchesBuiltinAndFiles) {
  const TriMesh torus = loadMesh("builtin:torus?n=12");
  EXPECT_GT(torus.faceCount(), 0);
  expectCube(loadMesh(writeFile("cube3.obj", cubeObj())));
}

// A UV sphere of radius 1 (80 x 40 quads, edges about 0.08) centred on `centre`, as OBJ text.
std::string sphereObj(const Vec3d& centre) {
  std::string s;
  char line[128];
  constexpr int n = 40;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = M_PI * i / n, ph = M_PI * j / n;
      std::snprintf(line, sizeof line, "v %.9f %.9f %.9f\n", centre.x() + std::sin(th) * std::cos(ph),
                    centre.y() + std::sin(th) * std::sin(ph), centre.z() + std::cos(th));
      s += line;
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const int a = i * 2 * n + j + 1, b = i * 2 * n + (j + 1) % (2 * n) + 1, c = a + 2 * n, d = b + 2 * n;
      if (i > 0) s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) + "\n";
      if (i < n - 1) s += "f " + std::to_string(a) + " " + std::to_string(d) + " " + std::to_string(c) + "\n";
    }
  return s;
}

// A mesh far from the origin for its size (a georeferenced scan) loses its shape in 32-bit
// floats before kinvis sees it: at 4.2e6 from the origin the 2-unit sphere's corners come in
// steps of 0.5, and hundreds of its triangles collapsed with no more than the dropped-triangle
// warning. Now one warning says why and what to do; at 1e4 it says the curvature is noisy; near
// the origin nothing.
TEST(MeshFormats, AMeshFarFromTheOriginForItsSizeIsNamed) {
  const auto warningsFor = [](const std::string& path) {
    std::vector<std::string> warnings;
    const log::Sink previous = log::setSink([&](log::Level level, const std::string& m) {
      if (level == log::Level::Warning) warnings.push_back(m);
    });
    loadMeshFile(path);
    log::setSink(previous);
    return warnings;
  };
  const std::vector<std::string> far = warningsFor(writeFile("far.obj", sphereObj(Vec3d(4.2e6, 5.1e5, 300))));
  ASSERT_EQ(far.size(), 2u);  // the collapsed triangles, then why
  EXPECT_NE(far[1].find("far.obj: coordinates reach 4.2e+06"), std::string::npos) << far[1];
  EXPECT_NE(far[1].find("steps of 0.5,"), std::string::npos) << far[1];
  EXPECT_NE(far[1].find("its triangles collapse"), std::string::npos) << far[1];
  EXPECT_NE(far[1].find("move the mesh near the origin (subtract about 4.2e+06 5.1e+05 300)"), std::string::npos) << far[1];
  const std::vector<std::string> middle = warningsFor(writeFile("middle.obj", sphereObj(Vec3d(1e4, 0, 0))));
  ASSERT_EQ(middle.size(), 1u);
  EXPECT_NE(middle[0].find("its curvature, and the directions particles follow, are noisy"), std::string::npos) << middle[0];
  EXPECT_TRUE(warningsFor(writeFile("near.obj", sphereObj(Vec3d(1000, 0, 0)))).empty());
  const CoordinateResolution r = coordinateResolution(loadMeshFile(writeFile("origin.obj", sphereObj(Vec3d::Zero()))));
  EXPECT_NEAR(r.medianEdge, 0.078, 0.004);
  EXPECT_EQ(r.step, 1.0 / (1 << 23));  // the float spacing at 1
}

// An STL soup whose facets face either way (as exports often do) loads as the cube, oriented
// outward as most of its facets were, with one warning saying how many were turned.
TEST(MeshFormats, StlFacetsFacingTheOtherWayAreTurned) {
  std::string stl = "solid soup\n";
  for (size_t f = 0; f < kCubeTriangles.size(); ++f) {
    auto t = kCubeTriangles[f];
    if (f % 4 == 1) std::swap(t[1], t[2]);  // three of the twelve face inwards
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int i : t)
      stl += "   vertex " + std::to_string(kCubeVertices[size_t(i)][0]) + " " + std::to_string(kCubeVertices[size_t(i)][1]) +
             " " + std::to_string(kCubeVertices[size_t(i)][2]) + "\n";
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid soup\n";
  std::vector<std::string> warnings;
  const log::Sink previous = log::setSink([&](log::Level level, const std::string& m) {
    if (level == log::Level::Warning) warnings.push_back(m);
  });
  const TriMesh mesh = loadMeshFile(writeFile("soup.stl", stl));
  log::setSink(previous);
  expectCube(mesh);  // signed volume +1: outward
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("soup.stl: turned 3 of 12 triangles to face as their neighbours do"), std::string::npos)
      << warnings[0];
}

TEST(MeshFormats, IsMeshPathByExtension) {
  for (const char* p : {"a.obj", "b.PLY", "dir/c.off", "d.stl", "e.gltf", "f.GLB"}) EXPECT_TRUE(isMeshPath(p)) << p;
  for (const char* p : {"a.nrrd", "b.nii.gz", "c", "d.obj.bak", "builtin:torus"}) EXPECT_FALSE(isMeshPath(p)) << p;
}

}  // namespace
}  // namespace kinvis
