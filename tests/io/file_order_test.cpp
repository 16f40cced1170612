// Per-vertex output in the file's vertex order (issue 14): the same mesh written with its vertex
// list shuffled (STL: its facets shuffled), in every format, gives the same curvature line for the
// same file vertex, and a vertex no face uses gets a `nan` line. Loaded order (faces' first use)
// would put the lines of the shuffled file against the wrong vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include "cli_run.hpp"
#include "io/mesh_files.hpp"
#include "kinvis/io/load_mesh.hpp"

namespace kinvis {
namespace {

using namespace testfiles;

/// A mesh as a file stores it: a vertex list (may hold unused vertices) and triangles into it.
struct FileMesh {
  std::vector<Vec3f> vertices;
  std::vector<std::array<int, 3>> triangles;
};

std::string num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", double(v));
  return buf;
}

std::string xyz(const Vec3f& p) { return num(p.x()) + " " + num(p.y()) + " " + num(p.z()); }

std::string toObj(const FileMesh& m) {
  std::string s = "# kinvis file-order test\n";
  for (const Vec3f& p : m.vertices) s += "v " + xyz(p) + "\n";
  for (const auto& t : m.triangles)
    s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  return s;
}

std::string toOff(const FileMesh& m) {
  std::string s = "OFF\n" + std::to_string(m.vertices.size()) + " " + std::to_string(m.triangles.size()) + " 0\n";
  for (const Vec3f& p : m.vertices) s += xyz(p) + "\n";
  for (const auto& t : m.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

std::string toPly(const FileMesh& m, bool binary) {
  std::string s = plyHeader(binary ? "binary_little_endian" : "ascii", int(m.vertices.size()), int(m.triangles.size()));
  for (const Vec3f& p : m.vertices) {
    if (!binary) s += xyz(p) + "\n";
    else
      for (int a = 0; a < 3; ++a) put<float>(s, p[a]);
  }
  for (const auto& t : m.triangles) {
    if (!binary) {
      s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
      continue;
    }
    put<uint8_t>(s, 3);
    for (int i : t) put<int32_t>(s, i);
  }
  return s;
}

std::string toStl(const FileMesh& m, bool binary) {
  std::string s;
  if (binary) {
    s.assign(80, ' ');
    put<uint32_t>(s, uint32_t(m.triangles.size()));
  } else {
    s = "solid shuffled\n";
  }
  for (const auto& t : m.triangles) {
    if (binary) {
      for (int k = 0; k < 3; ++k) put<float>(s, 0.f);
      for (int i : t)
        for (int a = 0; a < 3; ++a) put<float>(s, m.vertices[i][a]);
      put<uint16_t>(s, 0);
      continue;
    }
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int i : t) s += "   vertex " + xyz(m.vertices[i]) + "\n";
    s += "  endloop\n endfacet\n";
  }
  return binary ? s : s + "endsolid shuffled\n";
}

/// glTF 2.0 with one indexed primitive (float3 positions, uint32 indices); glb: binary container.
std::string toGltf(const FileMesh& m, bool glb) {
  std::string bin;
  Vec3f lo = m.vertices[0], hi = m.vertices[0];
  for (const Vec3f& p : m.vertices) {
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    for (int a = 0; a < 3; ++a) put<float>(bin, p[a]);
  }
  const size_t positionBytes = bin.size();
  for (const auto& t : m.triangles)
    for (int i : t) put<uint32_t>(bin, uint32_t(i));
  const std::string uri = glb ? "" : "\"uri\": \"data:application/octet-stream;base64," + base64(bin) + "\", ";
  std::string json = R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
  "buffers": [{)" + uri + "\"byteLength\": " + std::to_string(bin.size()) + R"(}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )" + std::to_string(positionBytes) + R"(},
                  {"buffer": 0, "byteOffset": )" + std::to_string(positionBytes) + ", \"byteLength\": " +
                     std::to_string(bin.size() - positionBytes) + R"(}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" + std::to_string(m.vertices.size()) +
                     ", \"type\": \"VEC3\", \"min\": [" + num(lo.x()) + ", " + num(lo.y()) + ", " + num(lo.z()) +
                     "], \"max\": [" + num(hi.x()) + ", " + num(hi.y()) + ", " + num(hi.z()) + R"(]},
                {"bufferView": 1, "componentType": 5125, "count": )" + std::to_string(3 * m.triangles.size()) +
                     R"(, "type": "SCALAR"}]})";
  return glb ? testfiles::glbContainer(json, bin) : json;
}

/// The distorted sphere (every vertex has its own curvature) as a file, vertices in load order.
FileMesh plainMesh() {
  const TriMesh mesh = loadMesh("builtin:sphere?n=4");
  FileMesh m;
  m.vertices = mesh.positions;
  for (const auto& t : mesh.triangles) m.triangles.push_back({t[0], t[1], t[2]});
  return m;
}

/// plain with its vertex list permuted and one unused vertex inserted; original[j] is the plain
/// vertex that file vertex j is (-1 for the unused one). Faces keep their order.
FileMesh shuffledMesh(const FileMesh& plain, std::vector<int>& original) {
  original.resize(plain.vertices.size());
  std::iota(original.begin(), original.end(), 0);
  std::mt19937 rng(14);
  std::shuffle(original.begin(), original.end(), rng);
  original.insert(original.begin() + 7, -1);
  std::vector<int> fileIndexOf(plain.vertices.size());
  FileMesh m;
  for (size_t j = 0; j < original.size(); ++j) {
    m.vertices.push_back(original[j] < 0 ? Vec3f(7.25f, -3.5f, 9.125f) : plain.vertices[original[j]]);
    if (original[j] >= 0) fileIndexOf[original[j]] = int(j);
  }
  for (const auto& t : plain.triangles) m.triangles.push_back({fileIndexOf[t[0]], fileIndexOf[t[1]], fileIndexOf[t[2]]});
  return m;
}

/// plain with its facets shuffled and their corners rotated (an STL has no vertex list); original[j]
/// is the plain vertex of the j-th distinct corner position in facet order: the STL's file order.
FileMesh shuffledSoup(const FileMesh& plain, std::vector<int>& original) {
  FileMesh m = plain;
  std::mt19937 rng(41);
  std::shuffle(m.triangles.begin(), m.triangles.end(), rng);
  for (auto& t : m.triangles) std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
  original.clear();
  std::vector<bool> seen(plain.vertices.size(), false);
  for (const auto& t : m.triangles)
    for (int i : t)
      if (!seen[i]) seen[i] = true, original.push_back(i);
  return m;
}

/// STL order of the plain facets: the j-th distinct corner in facet order.
std::vector<int> soupOrder(const FileMesh& m) {
  std::vector<int> order;
  std::vector<bool> seen(m.vertices.size(), false);
  for (const auto& t : m.triangles)
    for (int i : t)
      if (!seen[i]) seen[i] = true, order.push_back(i);
  return order;
}

using Line = std::array<double, 5>;

std::vector<Line> curvatureLines(const std::string& file) {
  const std::string out = file + ".curv.txt";
  const test::RunResult r = test::kinvis("curvature '" + file + "' -o '" + out + "'");
  EXPECT_EQ(r.code, 0) << r.output;
  std::vector<Line> lines;
  std::ifstream in(out);
  for (std::string text; std::getline(in, text);) {
    Line l;
    std::istringstream row(text);
    for (double& v : l) {
      std::string token;
      row >> token;
      v = std::strtod(token.c_str(), nullptr);
    }
    lines.push_back(l);
  }
  return lines;
}

/// Same principal curvatures, same principal direction up to sign.
void expectSameLine(const Line& a, const Line& b, const std::string& what) {
  EXPECT_NEAR(a[0], b[0], 1e-6 * (1 + std::abs(b[0]))) << what;
  EXPECT_NEAR(a[1], b[1], 1e-6 * (1 + std::abs(b[1]))) << what;
  EXPECT_GT(std::abs(a[2] * b[2] + a[3] * b[3] + a[4] * b[4]), 1 - 1e-6) << what;
}

struct Format {
  std::string ext;
  std::function<std::string(const FileMesh&)> write;
};

TEST(FileOrder, CurvatureLinesFollowTheShuffledVertexListInEveryFormat) {
  const FileMesh plain = plainMesh();
  const std::vector<Format> formats = {
      {"obj", toObj}, {"off", toOff}, {"ply", [](const FileMesh& m) { return toPly(m, false); }},
      {"ply", [](const FileMesh& m) { return toPly(m, true); }},
      {"gltf", [](const FileMesh& m) { return toGltf(m, false); }},
      {"glb", [](const FileMesh& m) { return toGltf(m, true); }}};
  std::vector<int> original;
  const FileMesh shuffled = shuffledMesh(plain, original);
  int n = 0;
  for (const Format& f : formats) {
    const std::string tag = f.ext + std::to_string(n++);
    const std::vector<Line> a = curvatureLines(writeFile("order_plain_" + tag + "." + f.ext, f.write(plain)));
    const std::vector<Line> b = curvatureLines(writeFile("order_shuffled_" + tag + "." + f.ext, f.write(shuffled)));
    ASSERT_EQ(a.size(), plain.vertices.size()) << tag;
    ASSERT_EQ(b.size(), shuffled.vertices.size()) << tag << ": one line per file vertex, unused ones too";
    int mismatched = 0;
    for (size_t j = 0; j < original.size(); ++j) {
      if (original[j] < 0) {
        for (double v : b[j]) EXPECT_TRUE(std::isnan(v)) << tag << ": the unused vertex " << j << " gets nan";
        continue;
      }
      expectSameLine(b[j], a[original[j]], tag + " file vertex " + std::to_string(j));
      mismatched += std::abs(b[j][0] - a[original[j]][0]) > 1e-6 * (1 + std::abs(a[original[j]][0]));
    }
    EXPECT_EQ(mismatched, 0) << tag;
  }
}

TEST(FileOrder, StlLinesFollowTheFirstAppearanceOfEachPosition) {
  const FileMesh plain = plainMesh();
  std::vector<int> original;
  const FileMesh soup = shuffledSoup(plain, original);
  const std::vector<int> plainOrder = soupOrder(plain);
  std::vector<int> lineOfPlainVertex(plain.vertices.size());
  for (size_t j = 0; j < plainOrder.size(); ++j) lineOfPlainVertex[plainOrder[j]] = int(j);
  for (bool binary : {false, true}) {
    const std::string tag = binary ? "stl-binary" : "stl-ascii";
    const std::vector<Line> a = curvatureLines(writeFile("order_plain_" + tag + ".stl", toStl(plain, binary)));
    const std::vector<Line> b = curvatureLines(writeFile("order_shuffled_" + tag + ".stl", toStl(soup, binary)));
    ASSERT_EQ(a.size(), plain.vertices.size()) << tag;
    ASSERT_EQ(b.size(), plain.vertices.size()) << tag;
    for (size_t j = 0; j < original.size(); ++j)
      expectSameLine(b[j], a[lineOfPlainVertex[original[j]]], tag + " vertex " + std::to_string(j));
  }
}

TEST(FileOrder, LoadedMeshMapsEachFileVertexToItsPosition) {
  const FileMesh plain = plainMesh();
  std::vector<int> original;
  const FileMesh shuffled = shuffledMesh(plain, original);
  for (const std::string ext : {"obj", "off", "ply", "gltf"}) {
    const std::string bytes = ext == "obj"   ? toObj(shuffled)
                              : ext == "off" ? toOff(shuffled)
                              : ext == "ply" ? toPly(shuffled, false)
                                             : toGltf(shuffled, false);
    const TriMesh mesh = loadMesh(writeFile("order_map." + ext, bytes));
    const std::vector<int32_t> order = mesh.fileOrder();
    ASSERT_EQ(order.size(), shuffled.vertices.size()) << ext;
    EXPECT_EQ(mesh.fileVertexCount(), int32_t(shuffled.vertices.size())) << ext;
    for (size_t j = 0; j < order.size(); ++j) {
      if (original[j] < 0) {
        EXPECT_EQ(order[j], -1) << ext << ": no face uses file vertex " << j;
        continue;
      }
      ASSERT_GE(order[j], 0) << ext << " file vertex " << j;
      EXPECT_LT((mesh.positions[order[j]] - shuffled.vertices[j]).norm(), 1e-6f) << ext << " file vertex " << j;
    }
  }
}

std::vector<std::string> textLines(const std::string& file) {
  std::vector<std::string> lines;
  std::ifstream in(file);
  for (std::string text; std::getline(in, text);) lines.push_back(text);
  return lines;
}

/// plain with vertices and faces both shuffled and corners rotated; original[j] as for shuffledMesh.
FileMesh shuffledEverything(const FileMesh& plain, std::vector<int>& original) {
  FileMesh m = shuffledMesh(plain, original);
  std::mt19937 rng(19);
  std::shuffle(m.triangles.begin(), m.triangles.end(), rng);
  for (auto& t : m.triangles) std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
  return m;
}

// Issue 19: the loader puts any file in the same space-filling memory order, so the file's order
// changes neither the curvature nor the simulation, bit for bit.
TEST(FileOrder, ShuffledFileGivesTheOrderedFilesCurvatureBitForBit) {
  const FileMesh plain = plainMesh();
  std::vector<int> original;
  const FileMesh shuffled = shuffledEverything(plain, original);
  const std::string a = writeFile("order_exact_plain.ply", toPly(plain, true));
  const std::string b = writeFile("order_exact_shuffled.ply", toPly(shuffled, true));
  ASSERT_EQ(test::kinvis("curvature '" + a + "' -o '" + a + ".txt'").code, 0);
  ASSERT_EQ(test::kinvis("curvature '" + b + "' -o '" + b + ".txt'").code, 0);
  const std::vector<std::string> la = textLines(a + ".txt"), lb = textLines(b + ".txt");
  ASSERT_EQ(la.size(), plain.vertices.size());
  ASSERT_EQ(lb.size(), shuffled.vertices.size());
  for (size_t j = 0; j < original.size(); ++j)
    EXPECT_EQ(lb[j], original[j] < 0 ? "nan nan nan nan nan" : la[original[j]]) << "file vertex " << j;
}

TEST(FileOrder, ShuffledFileSimulatesExactlyAsTheOrderedFile) {
  const FileMesh plain = plainMesh();
  std::vector<int> original;
  const FileMesh shuffled = shuffledEverything(plain, original);
  const std::string a = writeFile("order_sim_plain.obj", toObj(plain));
  const std::string b = writeFile("order_sim_shuffled.obj", toObj(shuffled));
  for (const std::string& f : {a, b}) {
    const test::RunResult r = test::kinvis("simulate '" + f + "' --particles 300 --steps 20 --threads 2 --metrics '" +
                                           f + ".json' --tracks '" + f + ".csv' --track-every 5");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  const std::vector<std::string> ta = textLines(a + ".csv"), tb = textLines(b + ".csv");
  ASSERT_GT(ta.size(), 300u);
  EXPECT_EQ(ta, tb);
}

TEST(FileOrder, BuiltinsAreTheirOwnOrder) {
  const TriMesh mesh = loadMesh("builtin:torus?n=12");
  EXPECT_TRUE(mesh.vertexOfFileVertex.empty());
  const std::vector<int32_t> order = mesh.fileOrder();
  ASSERT_EQ(int32_t(order.size()), mesh.vertexCount());
  for (size_t v = 0; v < order.size(); ++v) EXPECT_EQ(order[v], int32_t(v));
}

}  // namespace
}  // namespace kinvis
