// Space-filling memory order (issue 19): reordering keeps the surface (positions, triangles as
// position triples with their orientation, topology, area) and the file's vertex order, is the
// same for any storage order of the same surface, and puts neighbouring faces near in memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <random>

#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/mesh/spatial_order.hpp"
#include "kinvis/mesh/topology.hpp"

namespace kinvis {
namespace {

TriMesh builtin(const std::string& spec) { return makeBuiltinMesh(parseBuiltinSpec(spec)); }

/// mesh with vertices and faces permuted and each face's corners rotated, as a file might store it.
TriMesh shuffled(const TriMesh& mesh, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<int32_t> newIndex(mesh.positions.size());
  std::iota(newIndex.begin(), newIndex.end(), 0);
  std::shuffle(newIndex.begin(), newIndex.end(), rng);
  TriMesh out;
  out.positions.resize(mesh.positions.size());
  for (size_t v = 0; v < newIndex.size(); ++v) out.positions[newIndex[v]] = mesh.positions[v];
  std::vector<int32_t> faceOrder(mesh.triangles.size());
  std::iota(faceOrder.begin(), faceOrder.end(), 0);
  std::shuffle(faceOrder.begin(), faceOrder.end(), rng);
  for (int32_t f : faceOrder) {
    std::array<int32_t, 3> t;
    for (int k = 0; k < 3; ++k) t[k] = newIndex[mesh.triangles[f][k]];
    std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
    out.triangles.push_back(t);
  }
  return out;
}

/// Triangles as position triples, rotated to start at the smallest, sorted: the surface itself.
std::vector<std::array<float, 9>> surfaceOf(const TriMesh& mesh) {
  std::vector<std::array<float, 9>> s;
  for (const auto& t : mesh.triangles) {
    std::array<std::array<float, 3>, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = {mesh.positions[t[k]].x(), mesh.positions[t[k]].y(), mesh.positions[t[k]].z()};
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    std::array<float, 9> row;
    for (int k = 0; k < 9; ++k) row[k] = c[k / 3][k % 3];
    s.push_back(row);
  }
  std::sort(s.begin(), s.end());
  return s;
}

/// Mean |index difference| between faces that share an edge.
double meanNeighbourDistance(const TriMesh& mesh) {
  const MeshTopology topo = MeshTopology::build(mesh);
  double sum = 0;
  size_t count = 0;
  for (int32_t f = 0; f < mesh.faceCount(); ++f)
    for (int32_t g : topo.across[f])
      if (g >= 0) sum += std::abs(g - f), ++count;
  return sum / double(count);
}

TEST(SpatialOrder, MortonKeysOfExtremeBoxesStayInOrder) {
  // A box of finite floats may be 1e-39 or 6e38 across: the key still orders points along each
  // axis (no infinite scale, no overflow), and a point outside the box or NaN keys as the corner.
  for (const float side : {1e-39f, 1e-30f, 1.f, 1e30f, 3e38f}) {
    const Box3 box{Vec3f(-side, -side, -side) / 2.f, Vec3f(side, side, side) / 2.f};
    uint64_t previous = 0;
    for (int i = 0; i <= 8; ++i) {
      const float x = box.lo.x() + (box.hi.x() - box.lo.x()) / 8.f * float(i);
      const uint64_t key = mortonKey(Vec3f(std::min(x, box.hi.x()), box.lo.y(), box.lo.z()), box);
      if (i > 0) {
        EXPECT_GT(key, previous) << side << " " << i;
      }
      previous = key;
    }
    EXPECT_EQ(mortonKey(box.hi, box), (uint64_t(1) << 63) - 1) << side;
    EXPECT_EQ(mortonKey(Vec3f(std::nanf(""), 0, 0), box) & 1, 0u) << side;
  }
}

TEST(SpatialOrder, KeepsTheSurfaceTopologyAndArea) {
  const TriMesh before = shuffled(builtin("builtin:torus?n=40"), 3);
  TriMesh after = before;
  reorderSpatially(after);
  ASSERT_EQ(after.vertexCount(), before.vertexCount());
  ASSERT_EQ(after.faceCount(), before.faceCount());
  EXPECT_EQ(surfaceOf(after), surfaceOf(before));
  EXPECT_NEAR(after.area(), before.area(), 1e-6 * before.area());  // per-face float areas, summed in another order
  const MeshTopology a = MeshTopology::build(before), b = MeshTopology::build(after);
  EXPECT_EQ(b.componentCount, a.componentCount);
  EXPECT_EQ(b.boundaryEdges, a.boundaryEdges);
  EXPECT_EQ(b.nonManifoldEdges, a.nonManifoldEdges);
  // The file's order: file vertex i (here the input's vertex i) is where its position went.
  ASSERT_EQ(after.fileVertexCount(), before.vertexCount());
  const std::vector<int32_t> order = after.fileOrder();
  for (int32_t v = 0; v < before.vertexCount(); ++v) ASSERT_EQ(after.positions[order[v]], before.positions[v]) << v;
}

TEST(SpatialOrder, AnyStorageOrderOfTheSameSurfaceComesOutIdentical) {
  const TriMesh plain = builtin("builtin:sphere?n=12");
  TriMesh a = plain, b = shuffled(plain, 7), c = shuffled(plain, 8);
  for (TriMesh* m : {&a, &b, &c}) reorderSpatially(*m);
  EXPECT_EQ(b.positions, a.positions);
  EXPECT_EQ(b.triangles, a.triangles);
  EXPECT_EQ(c.positions, a.positions);
  EXPECT_EQ(c.triangles, a.triangles);
}

TEST(SpatialOrder, ComposesWithAnExistingFileOrderAndMovesCornerUvs) {
  TriMesh mesh = builtin("builtin:plane?n=8");
  const TriMesh plain = mesh;
  // A file order that lists the vertices backwards with one unused file vertex in front.
  mesh.vertexOfFileVertex.push_back(-1);
  for (int32_t v = mesh.vertexCount(); v-- > 0;) mesh.vertexOfFileVertex.push_back(v);
  for (const auto& t : mesh.triangles) {
    std::array<Vec2f, 3> uv;
    for (int k = 0; k < 3; ++k) uv[k] = mesh.positions[t[k]].head<2>() * 0.5f;  // uv = position / 2
    mesh.cornerUvs.push_back(uv);
  }
  reorderSpatially(mesh);
  const std::vector<int32_t> order = mesh.fileOrder();
  ASSERT_EQ(order.size(), size_t(plain.vertexCount() + 1));
  EXPECT_EQ(order[0], -1);
  for (int32_t v = 0; v < plain.vertexCount(); ++v)
    EXPECT_EQ(mesh.positions[order[1 + v]], plain.positions[plain.vertexCount() - 1 - v]);
  ASSERT_EQ(mesh.cornerUvs.size(), mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(mesh.cornerUvs[f][k], Vec2f(mesh.positions[mesh.triangles[f][k]].head<2>() * 0.5f)) << f;
}

TEST(SpatialOrder, NeighbouringFacesAreNearInMemory) {
  const TriMesh plain = builtin("builtin:sphere?n=40");  // 32,000 faces
  TriMesh mesh = shuffled(plain, 5);
  // Index span of a face's three corners: how far apart in memory its vertices are.
  const auto cornerSpread = [](const TriMesh& m) {
    double spread = 0;
    for (const auto& t : m.triangles) spread += std::max({t[0], t[1], t[2]}) - std::min({t[0], t[1], t[2]});
    return spread / m.faceCount();
  };
  const double random = meanNeighbourDistance(mesh), randomSpread = cornerSpread(mesh);
  reorderSpatially(mesh);
  const double ordered = meanNeighbourDistance(mesh), orderedSpread = cornerSpread(mesh);
  EXPECT_GT(random, 5000);
  EXPECT_LT(ordered, random / 20) << "random order " << random << ", Morton order " << ordered;
  EXPECT_LT(orderedSpread, randomSpread / 20) << "random order " << randomSpread << ", Morton order " << orderedSpread;
}

}  // namespace
}  // namespace kinvis
