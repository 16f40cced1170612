// Per-vertex curvature of a 1M-vertex torus on one thread (target: <= 1 s, docs/curvature.md).
// items_per_second = vertices per second of CPU time; the "Time" column is wall time.
// Arguments: vertices around the torus (x 1/4 around the tube), estimator, rings, degree.
#include <benchmark/benchmark.h>

#include "../tests/mesh/test_meshes.hpp"
#include "kinvis/mesh/curvature.hpp"

namespace {

const kinvis::test::TorusMesh& torus(int nu) {
  static int cachedNu = 0;
  static kinvis::test::TorusMesh cached;
  if (cachedNu != nu) {
    cached = kinvis::test::makeTorus(nu, nu / 4, 1, 0.4, 0.3, 7);  // irregular triangulation
    cachedNu = nu;
  }
  return cached;
}

void curvature(benchmark::State& state) {
  const kinvis::test::TorusMesh& t = torus(int(state.range(0)));
  kinvis::CurvatureOptions options;
  options.method = state.range(1) == 0 ? kinvis::CurvatureMethod::HeightFit
                                       : kinvis::CurvatureMethod::FaceTensor;
  options.rings = int(state.range(2));
  options.degree = int(state.range(3));
  options.threads = 1;
  for (auto _ : state) {
    kinvis::VertexCurvature c = kinvis::computeCurvature(t.mesh, options);
    benchmark::DoNotOptimize(c.k1.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * t.mesh.vertexCount());
  state.counters["vertices"] = double(t.mesh.vertexCount());
}

// Default (height fit, 2-ring cubic), then the cheaper variants and the face-tensor reference.
BENCHMARK(curvature)
    ->ArgNames({"nu", "face", "rings", "degree"})
    ->Args({2000, 0, 2, 3})
    ->Args({2000, 0, 2, 2})
    ->Args({2000, 0, 1, 2})
    ->Args({2000, 1, 2, 3})
    ->Args({632, 0, 2, 3})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
