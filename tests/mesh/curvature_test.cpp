// Curvature estimators against analytic surfaces (cylinder, sphere, plane, torus), the accuracy
// targets of docs/curvature.md, robustness on tiny and broken meshes, determinism, and the
// `kinvis curvature` command.
#include "kinvis/mesh/curvature.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "kinvis/core/error.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "mesh/test_meshes.hpp"

namespace kinvis {
namespace {

constexpr double kDeg = 180.0 / M_PI;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[size_t(q * double(v.size() - 1))];
}

/// Undirected angle between the estimated and exact first principal directions, degrees.
std::vector<double> directionErrors(const test::TorusMesh& t, const VertexCurvature& c) {
  std::vector<double> e;
  for (int32_t i = 0; i < t.mesh.vertexCount(); ++i)
    e.push_back(std::acos(std::min(1.0, std::abs(c.d1[i].dot(t.exactD1(i))))) * kDeg);
  return e;
}

/// Every field finite, frames orthonormal, |k1| >= |k2|.
void expectWellFormed(const VertexCurvature& c, int32_t vertices) {
  ASSERT_EQ(c.size(), vertices);
  ASSERT_EQ(c.normal.size(), size_t(vertices));
  ASSERT_EQ(c.d1.size(), size_t(vertices));
  ASSERT_EQ(c.d2.size(), size_t(vertices));
  ASSERT_EQ(c.k2.size(), size_t(vertices));
  for (int32_t v = 0; v < vertices; ++v) {
    ASSERT_TRUE(std::isfinite(c.k1[v]) && std::isfinite(c.k2[v])) << "vertex " << v;
    ASSERT_TRUE(c.normal[v].allFinite() && c.d1[v].allFinite() && c.d2[v].allFinite()) << v;
    EXPECT_NEAR(c.normal[v].norm(), 1, 1e-9) << v;
    EXPECT_NEAR(c.d1[v].norm(), 1, 1e-9) << v;
    EXPECT_NEAR(c.d2[v].norm(), 1, 1e-9) << v;
    EXPECT_NEAR(c.d1[v].dot(c.normal[v]), 0, 1e-9) << v;
    EXPECT_NEAR(c.d2[v].dot(c.normal[v]), 0, 1e-9) << v;
    EXPECT_NEAR(c.d1[v].dot(c.d2[v]), 0, 1e-9) << v;
    EXPECT_GE(std::abs(c.k1[v]), std::abs(c.k2[v])) << v;
  }
}

CurvatureOptions withMethod(CurvatureMethod m) {
  CurvatureOptions o;
  o.method = m;
  return o;
}

class CurvatureMethods : public ::testing::TestWithParam<CurvatureMethod> {};

// A cylinder of radius r: k1 = +1/r around the axis (convex for outward normals), k2 = 0 along it.
TEST_P(CurvatureMethods, CylinderGivesInverseRadiusWithinHalfPercent) {
  const double r = 0.4, height = 2;
  const TriMesh mesh = test::makeCylinder(r, height, 128, 101);
  const VertexCurvature c = computeCurvature(mesh, withMethod(GetParam()));
  expectWellFormed(c, mesh.vertexCount());
  int checked = 0;
  for (int32_t v = 0; v < mesh.vertexCount(); ++v) {
    const Vec3d p = mesh.positions[v].cast<double>();
    if (p.z() < 0.2 || p.z() > height - 0.2) continue;  // away from the open boundary
    ++checked;
    ASSERT_NEAR(c.k1[v], 1 / r, 0.005 / r) << "vertex " << v << " z " << p.z();
    ASSERT_NEAR(c.k2[v], 0, 0.005 / r) << v;
    ASSERT_LT(std::abs(c.d1[v].z()), 1e-3) << v;  // d1 goes around the axis
    ASSERT_GT(c.normal[v].dot(Vec3d(p.x(), p.y(), 0).normalized()), 1 - 1e-6) << v;
  }
  EXPECT_GT(checked, 10000);
}

// Reversed winding flips the normals and so the sign of the curvature.
TEST_P(CurvatureMethods, ReversedWindingFlipsSign) {
  TriMesh mesh = test::makeCylinder(0.5, 2, 64, 65);
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  const VertexCurvature c = computeCurvature(mesh, withMethod(GetParam()));
  const int32_t v = 32 * 64 + 5;  // middle row
  EXPECT_NEAR(c.k1[v], -2.0, 0.01);
  const Vec3d p = mesh.positions[v].cast<double>();
  EXPECT_LT(c.normal[v].dot(Vec3d(p.x(), p.y(), 0).normalized()), -0.99);
}

// A sphere is umbilic: both curvatures 1/R.
TEST_P(CurvatureMethods, SphereIsUmbilic) {
  const double radius = 2;
  const TriMesh mesh = test::makeSphere(radius, 96, 48);
  const VertexCurvature c = computeCurvature(mesh, withMethod(GetParam()));
  expectWellFormed(c, mesh.vertexCount());
  std::vector<double> err;
  for (int32_t v = 0; v < mesh.vertexCount(); ++v) {
    err.push_back(std::max(std::abs(c.k1[v] * radius - 1), std::abs(c.k2[v] * radius - 1)));
    EXPECT_GT(c.normal[v].dot(mesh.positions[v].cast<double>().normalized()), 0.999) << v;
  }
  EXPECT_LT(quantile(err, 0.5), 0.005);
  EXPECT_LT(quantile(err, 1.0), 0.05);
}

// A plane has zero curvature everywhere, boundary and corners included.
TEST_P(CurvatureMethods, PlaneIsFlat) {
  const TriMesh mesh = test::makePlane(20);
  const VertexCurvature c = computeCurvature(mesh, withMethod(GetParam()));
  expectWellFormed(c, mesh.vertexCount());
  for (int32_t v = 0; v < mesh.vertexCount(); ++v) {
    EXPECT_LT(std::abs(c.k1[v]), 1e-9) << v;
    EXPECT_GT(c.normal[v].z(), 1 - 1e-12) << v;
  }
}

// Meshes too small or too broken for a fit still give finite, orthonormal results.
TEST_P(CurvatureMethods, TinyAndBrokenMeshesStayFinite) {
  std::vector<TriMesh> meshes;
  TriMesh one;
  one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};  // vertex 3 is isolated
  one.triangles = {{0, 1, 2}};
  meshes.push_back(one);
  TriMesh two = one;
  two.positions.push_back({1, 1, 0.3f});
  two.triangles.push_back({1, 4, 2});
  meshes.push_back(two);
  TriMesh fin = two;  // non-manifold edge (three faces), a repeated-index face, a duplicate point
  fin.positions.push_back({0.5f, 0.5f, 1});
  fin.positions.push_back({0, 0, 0});
  fin.triangles.push_back({1, 2, 5});
  fin.triangles.push_back({0, 0, 1});
  fin.triangles.push_back({6, 1, 5});
  meshes.push_back(fin);
  TriMesh sliver;  // zero-area triangles: collinear and coincident points
  sliver.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 0, 0}};
  sliver.triangles = {{0, 1, 2}, {1, 2, 3}};
  meshes.push_back(sliver);
  meshes.push_back(TriMesh{});
  for (const TriMesh& m : meshes) {
    const VertexCurvature c = computeCurvature(m, withMethod(GetParam()));
    expectWellFormed(c, m.vertexCount());
  }
  // A cylinder strip only two rows high: every vertex on the boundary.
  const TriMesh strip = test::makeCylinder(0.5, 0.05, 64, 2);
  const VertexCurvature c = computeCurvature(strip, withMethod(GetParam()));
  expectWellFormed(c, strip.vertexCount());
}

// Each vertex is computed on its own: the thread count cannot change a bit.
TEST_P(CurvatureMethods, SameResultOnAnyThreadCount) {
  const test::TorusMesh t = test::makeTorus(120, 50, 1, 0.4, 0.3, 5);
  CurvatureOptions o = withMethod(GetParam());
  o.threads = 1;
  const VertexCurvature a = computeCurvature(t.mesh, o);
  o.threads = 3;
  const VertexCurvature b = computeCurvature(t.mesh, o);
  EXPECT_EQ(a.k1, b.k1);
  EXPECT_EQ(a.k2, b.k2);
  EXPECT_TRUE(a.d1 == b.d1);
  EXPECT_TRUE(a.normal == b.normal);
}

INSTANTIATE_TEST_SUITE_P(Curvature, CurvatureMethods,
                         ::testing::Values(CurvatureMethod::HeightFit, CurvatureMethod::FaceTensor),
                         [](const auto& info) {
                           return info.param == CurvatureMethod::HeightFit ? "HeightFit"
                                                                           : "FaceTensor";
                         });

// Targets: torus R = 1, r = 0.4, 100k vertices; median d1 error <= 0.05 deg on a regular grid.
TEST(Curvature, TorusRegularDirectionWithinTarget) {
  const test::TorusMesh t = test::makeTorus(500, 200);
  const VertexCurvature c = computeCurvature(t.mesh);
  expectWellFormed(c, t.mesh.vertexCount());
  const std::vector<double> e = directionErrors(t, c);
  EXPECT_LE(quantile(e, 0.5), 0.05);
  EXPECT_LE(quantile(e, 0.9), 0.1);
  std::vector<double> k1, k2;
  for (int32_t i = 0; i < t.mesh.vertexCount(); ++i) {
    k1.push_back(std::abs(c.k1[i] - t.exactK1(i)) / t.exactK1(i));
    k2.push_back(std::abs(c.k2[i] - t.exactK2(i)) * t.r);
  }
  EXPECT_LT(quantile(k1, 0.5), 2e-3);
  EXPECT_LT(quantile(k2, 0.9), 2e-3);
}

// Irregular: (u, v) jittered by up to 0.3 grid steps, points exactly on the torus, random quad
// diagonals; median <= 0.1 deg and 90th percentile <= 0.3 deg.
TEST(Curvature, TorusIrregularDirectionWithinTarget) {
  const test::TorusMesh t = test::makeTorus(500, 200, 1, 0.4, 0.3, 11);
  const VertexCurvature c = computeCurvature(t.mesh);
  expectWellFormed(c, t.mesh.vertexCount());
  const std::vector<double> e = directionErrors(t, c);
  EXPECT_LE(quantile(e, 0.5), 0.1);
  EXPECT_LE(quantile(e, 0.9), 0.3);
  EXPECT_LE(quantile(e, 1.0), 2.0);  // no outliers either
  std::vector<double> k1;
  for (int32_t i = 0; i < t.mesh.vertexCount(); ++i)
    k1.push_back(std::abs(c.k1[i] - t.exactK1(i)) / t.exactK1(i));
  EXPECT_LT(quantile(k1, 0.9), 5e-3);
}

// The reference estimator is exact to the same level on a regular grid, but not on an irregular
// one (why HeightFit is the default: docs/curvature.md).
TEST(Curvature, FaceTensorReferenceOnTorus) {
  const CurvatureOptions o = withMethod(CurvatureMethod::FaceTensor);
  const test::TorusMesh regular = test::makeTorus(250, 100);
  EXPECT_LE(quantile(directionErrors(regular, computeCurvature(regular.mesh, o)), 0.5), 0.05);
  const test::TorusMesh irregular = test::makeTorus(250, 100, 1, 0.4, 0.3, 11);
  const double faceMedian =
      quantile(directionErrors(irregular, computeCurvature(irregular.mesh, o)), 0.5);
  const double fitMedian =
      quantile(directionErrors(irregular, computeCurvature(irregular.mesh)), 0.5);
  EXPECT_GT(faceMedian, 0.1);
  EXPECT_LT(fitMedian, faceMedian / 10);
}

// The cheaper height-fit variants still work (quadric over the 1-ring, no cubic terms).
TEST(Curvature, QuadricOneRingVariant) {
  CurvatureOptions o;
  o.rings = 1;
  o.degree = 2;
  const test::TorusMesh t = test::makeTorus(250, 100);
  const VertexCurvature c = computeCurvature(t.mesh, o);
  expectWellFormed(c, t.mesh.vertexCount());
  EXPECT_LE(quantile(directionErrors(t, c), 0.5), 0.1);
  o.normalIterations = 2;
  EXPECT_LE(quantile(directionErrors(t, computeCurvature(t.mesh, o)), 0.5), 0.1);
}

TEST(Curvature, RejectsBadOptions) {
  const TriMesh mesh = test::makePlane(4);
  CurvatureOptions o;
  o.rings = 3;
  EXPECT_THROW(computeCurvature(mesh, o), InputError);
  o = {};
  o.degree = 4;
  EXPECT_THROW(computeCurvature(mesh, o), InputError);
  o = {};
  o.normalIterations = -1;
  EXPECT_THROW(computeCurvature(mesh, o), InputError);
}

// ---- kinvis curvature ----

std::filesystem::path testDir(const std::string& name) {
  const char* tmp = std::getenv("KINVIS_TEST_TMP");
  std::filesystem::path dir = std::filesystem::path(tmp ? tmp : "/tmp") /
                              ("curvature_" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

int run(const std::string& args) {
  const int status = std::system((std::string(KINVIS_EXE) + " " + args + " 2>/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CurvatureCommand, WritesOneLinePerVertexAndMetrics) {
  const auto dir = testDir("ok");
  const std::string spec = "builtin:cylinder?r=0.5&h=2&n=64";
  const auto out = dir / "k.txt", metrics = dir / "m.json";
  ASSERT_EQ(run("curvature '" + spec + "' -o " + out.string() + " --metrics " + metrics.string()),
            0);
  const TriMesh mesh = makeBuiltinMesh(parseBuiltinSpec(spec));
  std::ifstream in(out);
  std::string line;
  int32_t lines = 0, nearAxisMiddle = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    double k1, k2, dx, dy, dz;
    ASSERT_TRUE(s >> k1 >> k2 >> dx >> dy >> dz) << line;
    EXPECT_NEAR(dx * dx + dy * dy + dz * dz, 1, 1e-6);
    ASSERT_LT(lines, mesh.vertexCount());
    if (std::abs(mesh.positions[lines].z()) < 0.5) {  // middle, away from the open ends
      ++nearAxisMiddle;
      EXPECT_NEAR(k1, 2.0, 0.01) << "vertex " << lines;
      EXPECT_LT(std::abs(dz), 1e-3);
    }
    ++lines;
  }
  EXPECT_EQ(lines, mesh.vertexCount());
  EXPECT_GT(nearAxisMiddle, 0);
  std::ifstream mj(metrics);
  const nlohmann::json j = nlohmann::json::parse(mj);
  EXPECT_EQ(j.at("vertices").get<int>(), mesh.vertexCount());
  EXPECT_EQ(j.at("faces").get<int>(), mesh.faceCount());
  EXPECT_GE(j.at("curvature_seconds").get<double>(), 0.0);
}

TEST(CurvatureCommand, BadInputExitsTwoWithoutFiles) {
  const auto dir = testDir("bad");
  EXPECT_EQ(run("curvature builtin:torus -o " + (dir / "missing" / "k.txt").string()), 2);
  EXPECT_EQ(run("curvature " + (dir / "nope.obj").string() + " -o " + (dir / "k.txt").string()),
            2);
  EXPECT_EQ(run("curvature builtin:torus --method magic -o " + (dir / "k.txt").string()), 2);
  EXPECT_EQ(run("curvature builtin:torus --rings 5 -o " + (dir / "k.txt").string()), 2);
  EXPECT_EQ(run("curvature builtin:torus -o " + (dir / "k.txt").string() + " --metrics " +
                (dir / "missing" / "m.json").string()),
            2);
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // no output, no temporaries left behind
}

}  // namespace
}  // namespace kinvis
