// The texture-atlas timings that were once asserted in unit tests (issue 18: timings belong in
// benchmarks): building the atlas of a 200k-triangle sphere (target: about 2 s on one core) and one
// frame of 100,000 surface splats + dilation at 2048^2 (target: well under a second).
#include <benchmark/benchmark.h>

#include <random>

#include "kinvis/bake/surface_splat.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/mesh/atlas.hpp"
#include "kinvis/mesh/topology.hpp"

namespace {

using namespace kinvis;

void BM_Atlas200kTriangles(benchmark::State& state) {
  const TriMesh mesh = makeBuiltinMesh(parseBuiltinSpec("builtin:sphere?n=100"));
  const MeshTopology topo = MeshTopology::build(mesh);
  for (auto _ : state) {
    const SurfaceAtlas atlas = buildAtlas(mesh, topo, AtlasOptions{});
    benchmark::DoNotOptimize(atlas.fill);
  }
  state.counters["faces"] = double(mesh.faceCount());
}
BENCHMARK(BM_Atlas200kTriangles)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

void BM_SurfaceSplat100k(benchmark::State& state) {
  const TriMesh mesh = makeBuiltinMesh(parseBuiltinSpec("builtin:sphere"));
  const MeshTopology topo = MeshTopology::build(mesh);
  const SurfaceAtlas atlas = buildAtlas(mesh, topo, AtlasOptions{});
  const SurfaceSplatter splatter(mesh, topo, atlas);
  std::vector<float> image(size_t(atlas.size) * atlas.size, 0.f);
  for (auto _ : state) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int32_t> anyFace(0, mesh.faceCount() - 1);
    std::uniform_real_distribution<float> uni(0, 1);
    std::fill(image.begin(), image.end(), 0.f);
    for (int i = 0; i < 100000; ++i) {
      float u = uni(rng), v = uni(rng);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      splatter.splat(anyFace(rng), u, v, 0.01f, image.data());
    }
    splatter.dilate(image.data());
    benchmark::DoNotOptimize(image.data());
  }
  state.SetItemsProcessed(state.iterations() * 100000);
}
BENCHMARK(BM_SurfaceSplat100k)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
