// Volume performance (issue 4): derived-field precompute of a 256^3 volume, and volume simulation
// steps with all rules (target 100k particles at >= 30 steps/s on 2 cores).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>

#include "kinvis/data/builtin_volumes.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/particles/volume_domain.hpp"
#ifdef KINVIS_BENCH_RENDER
#include "kinvis/core/rng.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/render/egl_context.hpp"
#include "kinvis/render/framebuffer.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/render/volume_pass.hpp"
#endif

namespace kinvis {
namespace {

/// Every brick of the fields computed (value, gradient, Hessian): what the whole grid costs.
void BM_VolumeFieldsPrecompute(benchmark::State& state) {
  const int n = int(state.range(0));
  const auto v = std::make_shared<const ScalarVolume>(makeBuiltinVolume(parseBuiltinSpec("builtin:blobs?n=" + std::to_string(n))));
  size_t bytes = 0;
  for (auto _ : state) {
    const VolumeFields fields(v, {});
    std::vector<uint32_t> all(size_t(fields.brickDims().prod()));
    for (size_t b = 0; b < all.size(); ++b) all[b] = uint32_t(b);
    fields.prepare(all);
    bytes = fields.bytes();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["field_MiB"] = double(bytes) / (1 << 20);
  state.counters["voxels"] = double(v->voxelCount());
}
BENCHMARK(BM_VolumeFieldsPrecompute)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->Iterations(1);

/// The fields a domain on one level set computes: the value bounds and the bricks near it.
void BM_VolumeFieldsNearOneLevelSet(benchmark::State& state) {
  const int n = int(state.range(0));
  const auto v = std::make_shared<const ScalarVolume>(makeBuiltinVolume(parseBuiltinSpec("builtin:blobs?n=" + std::to_string(n))));
  size_t bytes = 0, bricks = 0;
  for (auto _ : state) {
    const VolumeDomain domain(v, ParticleTransferFunction::narrow({0.5}, 1e-4));
    bytes = domain.fields().bytes();
    bricks = domain.fields().bricksComputed();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["field_MiB"] = double(bytes) / (1 << 20);
  state.counters["bricks"] = double(bricks);
}
BENCHMARK(BM_VolumeFieldsNearOneLevelSet)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_VolumeSimulationStep(benchmark::State& state) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:orbital?n=128"));
  auto domain = std::make_shared<VolumeDomain>(v, ParticleTransferFunction::narrow({0.2, 0.5}, 1e-5));
  SimulationOptions opt;
  opt.particles = size_t(state.range(0));
  Simulation sim(domain, opt);
  for (int s = 0; s < 5; ++s) sim.step();
  for (auto _ : state) sim.step();
  state.counters["steps_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(state.iterations()) * double(opt.particles), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VolumeSimulationStep)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VolumeAdvance(benchmark::State& state) {
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:orbital?n=128"));
  const VolumeDomain domain(v, ParticleTransferFunction::narrow({0.2, 0.5}, 1e-5));
  const size_t n = size_t(state.range(0));
  ParticleSet ps;
  ps.resize(n);
  const auto sites = domain.spawnSites(n, 1);
  for (size_t i = 0; i < n; ++i) {
    Rng rng(1, i);
    domain.place(ps, i, sites[i], rng);
  }
  LocalFrames frames;
  for (auto _ : state) {
    domain.advance(ps, 0.5f * domain.fields().voxel());
    domain.sampleFrames(ps, frames);
  }
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(state.iterations()) * double(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VolumeAdvance)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef KINVIS_BENCH_RENDER
// Ray casting a 256^3 volume into 512 x 512 (issue 4 compares with VTK 9.1 on llvmpipe).
void BM_VolumeRaycast(benchmark::State& state) {
  const int n = int(state.range(0));
  const ScalarVolume v = makeBuiltinVolume(parseBuiltinSpec("builtin:blobs?n=" + std::to_string(n)));
  EglContext context;
  Framebuffer target(512, 512);
  VolumePass pass(v, TransferFunction::preset(state.range(2) ? "tissue" : "bone"));
  VolumeStyle style;
  style.stepVoxels = float(state.range(1)) / 10.0f;
  style.shading = state.range(3) != 0;
  Camera camera;
  camera.fitToBox(v.bounds(), 1.0f);
  const CameraView view = camera.view(512, 512);
  Image image;
  auto frame = [&] {
    target.bind();
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    pass.draw(view, style);
    target.read(image);  // waits for the frame
  };
  frame();  // compiles the shader
  for (auto _ : state) frame();
  state.counters["frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(context.renderer());
}
// Args: volume size, step in tenths of a voxel, TF (0 = sparse "bone", 1 = dense "tissue"),
// gradient shading (0 off, 1 on): the columns of VTK's numbers in ANCHORS.md, and step 1.
BENCHMARK(BM_VolumeRaycast)
    ->Args({256, 5, 0, 0})
    ->Args({256, 5, 1, 0})
    ->Args({256, 5, 1, 1})
    ->Args({256, 10, 1, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// A scan's frame at 1024 x 768: the ray caster, shaded, over the particles of the bone's level
// set, drawn from the scan's fields as `kinvis render` draws it. This is the frame
// docs/PERFORMANCE.md compares with VTK's CPU ray caster: bench/vtk_raycast.py renders the same
// scan with the same TF points, size, sampling step and whole-scan view. The scan is the file
// KINVIS_BENCH_SCAN (`write_scan 512 s512.mhd`: bone at 1600); without it, skipped.
void BM_ScanFrame(benchmark::State& state) {
  const char* path = std::getenv("KINVIS_BENCH_SCAN");
  if (!path) {
    state.SkipWithError("set KINVIS_BENCH_SCAN to a scan written by write_scan");
    return;
  }
  constexpr int kW = 1024, kH = 768;
  const auto v = std::make_shared<const ScalarVolume>(loadVolume(path));
  const VolumeDomain domain(v, ParticleTransferFunction::narrow({1600.0}, 1.0));
  constexpr size_t kParticles = 12000;  // what `kinvis render` gives a 1024 x 768 frame
  ParticleSet ps;
  ps.resize(kParticles);
  const auto sites = domain.spawnSites(kParticles, 1);
  std::vector<ParticleInstance> instances(kParticles);
  for (size_t i = 0; i < kParticles; ++i) {
    Rng rng(1, i);
    domain.place(ps, i, sites[i], rng);
    instances[i] = ParticleInstance{ps.px[i], ps.py[i], ps.pz[i], 4.2f, 0, 0, 1, packRgba(Vec3f(1.0f, 0.8f, 0.2f))};
  }
  // The TF of bench/vtk_raycast.py: transparent below 1400, bone from 1800.
  const TransferFunction tf({{0, {0, 0, 0, 0}}, {1400, {0.9f, 0.85f, 0.75f, 0}}, {1800, {0.95f, 0.9f, 0.8f, 0.6f}},
                             {4095, {1, 1, 1, 0.8f}}});
  EglContext context;
  Framebuffer target(kW, kH);
  SceneContent content;
  content.volume = v.get();
  content.tf = tf;
  content.fields = &domain.fields();
  SceneRenderer scene(content);
  SceneSettings settings;
  settings.volume.stepVoxels = 0.5f;
  settings.volume.shading = true;
  Camera camera;
  camera.fitToBox(v->bounds(), float(kW) / kH);
  const CameraView view = camera.view(kW, kH);
  Image image;
  auto frame = [&] {
    target.bind();
    scene.draw(view, settings, instances, v->bounds().diagonal());
    target.read(image);  // waits for the frame
  };
  frame();  // compiles the shaders
  for (auto _ : state) frame();
  state.counters["frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(context.renderer());
}
BENCHMARK(BM_ScanFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5)->Repetitions(3)->ReportAggregatesOnly(true);
#endif

}  // namespace
}  // namespace kinvis

BENCHMARK_MAIN();
