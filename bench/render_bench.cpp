// Frame time of the renderer on this machine (issue 3 target: <= 60 ms at 1024x768 for a
// 200 k-triangle mesh with 100 k particles, each shape, on llvmpipe). Includes the appearance
// stage, instance upload, drawing and read-back, i.e. everything a batch frame costs but the
// simulation step and the encoder.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "kinvis/core/rng.hpp"
#include "kinvis/data/builtin_meshes.hpp"
#include "kinvis/look/appearance.hpp"
#include "kinvis/render/scene_renderer.hpp"

namespace kinvis {
namespace {

struct Scene {
  TriMesh mesh;
  ParticleSet particles;
  LocalFrames frames;
  std::unique_ptr<OffscreenRenderer> renderer;
  Camera camera;
};

// The 200 k-triangle sphere, closed (the far side is culled, with its particles) or open: a cap
// around +z removed, so every face and particle is drawn as on a scanned, open surface.
Scene makeScene(bool open) {
  Scene s;
  s.mesh = makeBuiltinMesh(parseBuiltinSpec("builtin:sphere?n=100"));  // 200 k triangles
  if (open) {
    const float top = 0.95f * s.mesh.bounds().hi.z();
    std::erase_if(s.mesh.triangles, [&](const std::array<int32_t, 3>& t) {
      return s.mesh.positions[t[0]].z() > top;
    });
  }
  const size_t n = 100000;
  s.particles.resize(n);
  s.frames.resize(n);
  Rng rng(7);
  for (size_t i = 0; i < n; ++i) {
    // On a random face: barycentric sample, normal of the face.
    const auto& t = s.mesh.triangles[rng.below(s.mesh.triangles.size())];
    float u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3f& a = s.mesh.positions[t[0]];
    const Vec3f p = a + u * (s.mesh.positions[t[1]] - a) + v * (s.mesh.positions[t[2]] - a);
    const Vec3f nrm = p.normalized();
    const Vec3f d = nrm.cross(Vec3f(0, 0, 1)).normalized();
    s.particles.setPosition(i, p);
    s.particles.setDirection(i, d);
    s.particles.id[i] = uint32_t(i);
    s.frames.nx[i] = nrm.x(), s.frames.ny[i] = nrm.y(), s.frames.nz[i] = nrm.z();
  }
  s.renderer = std::make_unique<OffscreenRenderer>(1024, 768, &s.mesh);
  s.camera.fitToBox(s.mesh.bounds(), 1024.0f / 768.0f);
  return s;
}

// Each scene has its own context, current from its creation on: every closed run comes first.
Scene& scene(bool open) {
  static Scene closed = makeScene(false);
  if (!open) return closed;
  static Scene holed = makeScene(true);
  return holed;
}

void frames(benchmark::State& state, bool open) {
  Scene& s = scene(open);
  ParticleStyle style;
  style.shape = ParticleShape(state.range(0));
  style.colorModes = kColorDirection;
  SceneSettings settings;
  settings.shape = style.shape;
  Appearance appearance(style);
  std::vector<ParticleInstance> instances;
  Image image;
  int frame = 0;
  for (auto _ : state) {
    Camera c = s.camera;
    c.azimuthDeg += 0.3f * float(frame++);
    const CameraView view = c.view(1024, 768);
    ViewInfo info{view.eye, view.lightDirWorld, view.worldPerPixel};
    info.hiddenSide = s.renderer->scene().hiddenSideSign(view);
    appearance.update(s.particles, s.frames, info, instances);
    s.renderer->render(view, settings, instances, s.mesh.bounds().diagonal(), image);
    benchmark::DoNotOptimize(image.rgb.data());
  }
  state.SetLabel(particleShapeName(style.shape) + (open ? " open" : ""));
}

void BM_Frame(benchmark::State& state) { frames(state, false); }
void BM_FrameOpen(benchmark::State& state) { frames(state, true); }
BENCHMARK(BM_Frame)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_FrameOpen)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace kinvis

BENCHMARK_MAIN();
