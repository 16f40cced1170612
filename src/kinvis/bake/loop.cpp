#include "kinvis/bake/loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace kinvis {

float maxLoopLifetime(const LoopOptions& options) {
  // Lifetimes reach 1.5 x the mean; two frames of margin cover the step on which a particle
  // is found too old and the frame it was born in.
  return float(std::max(options.frames - 2, 0) * options.stepsPerFrame) / 1.5f;
}

double loopDirectionConsistency(const LoopedSequence& loop, int f, float radius) {
  const LoopSample* s = loop.frame(f);
  const size_t n = loop.frameSize(f);
  if (n < 2 || !(radius > 0)) return 0;
  // Samples sorted by a grid cell of edge `radius`; each sample looks in the 27 cells around it.
  const float inv = 1.f / radius;
  auto cellOf = [&](float x) { return int64_t(std::floor(x * inv)); };
  auto keyOf = [](int64_t x, int64_t y, int64_t z) {
    return (uint64_t(x + (1 << 20)) << 42) | (uint64_t(y + (1 << 20)) << 21) | uint64_t(z + (1 << 20));
  };
  std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
  for (size_t i = 0; i < n; ++i) keyed[i] = {keyOf(cellOf(s[i].x), cellOf(s[i].y), cellOf(s[i].z)), uint32_t(i)};
  std::sort(keyed.begin(), keyed.end());
  double sum = 0;
  size_t counted = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3f p(s[i].x, s[i].y, s[i].z), d(s[i].dx, s[i].dy, s[i].dz), normal(s[i].nx, s[i].ny, s[i].nz);
    const int64_t cx = cellOf(p.x()), cy = cellOf(p.y()), cz = cellOf(p.z());
    Vec3f flock = Vec3f::Zero();
    for (int64_t dz = -1; dz <= 1; ++dz)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dx = -1; dx <= 1; ++dx) {
          const uint64_t key = keyOf(cx + dx, cy + dy, cz + dz);
          auto it = std::lower_bound(keyed.begin(), keyed.end(), std::make_pair(key, uint32_t(0)));
          for (; it != keyed.end() && it->first == key; ++it) {
            const LoopSample& o = s[it->second];
            if (it->second == i || normal.dot(Vec3f(o.nx, o.ny, o.nz)) <= 0) continue;
            const float r = (Vec3f(o.x, o.y, o.z) - p).norm();
            if (r < radius) flock += (1.f - r / radius) * Vec3f(o.dx, o.dy, o.dz);
          }
        }
    const float len = flock.norm();
    if (!(len > 0)) continue;
    sum += d.dot(flock) / len;
    ++counted;
  }
  return counted ? sum / double(counted) : 0;
}

double loopDirectionConsistency(const LoopedSequence& loop, float radius) {
  double sum = 0;
  for (int f = 0; f < loop.frames; ++f) sum += loopDirectionConsistency(loop, f, radius);
  return loop.frames > 0 ? sum / loop.frames : 0;
}

float levelRank(uint32_t id) {
  // A 32-bit integer hash (splitmix-style finaliser): ids are consecutive, ranks must not be.
  uint32_t h = id + 0x9e3779b9u;
  h = (h ^ (h >> 16)) * 0x85ebca6bu;
  h = (h ^ (h >> 13)) * 0xc2b2ae35u;
  h ^= h >> 16;
  return float(h >> 8) * (1.0f / 16777216.0f);
}

float levelDensity(int level) { return std::ldexp(1.0f, -level); }

namespace {

// The particles of the current state, with the frames refreshed at their positions.
void capture(Simulation& simulation, int windowFrame, std::vector<LoopSample>& out,
             std::vector<int>& frameOf) {
  simulation.refreshFrames();
  const ParticleSet& p = simulation.particles();
  const LocalFrames& f = simulation.frames();
  for (size_t i = 0; i < p.size(); ++i) {
    out.push_back({p.px[i], p.py[i], p.pz[i], p.dx[i], p.dy[i], p.dz[i], f.nx[i], f.ny[i], f.nz[i],
                   p.face[i], p.u[i], p.v[i], p.iso[i], p.id[i], 0.0f});
    frameOf.push_back(windowFrame);
  }
}

}  // namespace

LoopedSequence recordLoop(Simulation& simulation, const LoopOptions& options) {
  const int T = options.frames;
  if (T < 2 || options.stepsPerFrame < 1 || options.warmupSteps < 0) {
    throw std::invalid_argument("recordLoop: needs at least 2 frames and 1 step per frame");
  }
  const float lifetime = simulation.options().lifetime;
  if (!(lifetime > 0) || lifetime > maxLoopLifetime(options) * 1.0001f) {
    throw std::invalid_argument("recordLoop: mean lifetime " + std::to_string(lifetime) +
                                " steps must be in (0, " + std::to_string(maxLoopLifetime(options)) +
                                "] for a loop of " + std::to_string(T) + " frames");
  }
  for (int s = 0; s < options.warmupSteps; ++s) simulation.step();

  // Window frames 0..2T: frame 0 tells which particles were born before the window; particles
  // first seen in frames 1..T are born inside it and fold onto loop frame (frame - 1) mod T.
  std::vector<LoopSample> all;
  std::vector<int> frameOf;
  all.reserve(simulation.particles().size() * size_t(2 * T + 1));
  frameOf.reserve(all.capacity());
  capture(simulation, 0, all, frameOf);
  for (int k = 1; k <= 2 * T; ++k) {
    for (int s = 0; s < options.stepsPerFrame; ++s) simulation.step();
    capture(simulation, k, all, frameOf);
  }

  std::unordered_map<uint32_t, int> birth;  // first window frame each id was seen in
  birth.reserve(all.size() / size_t(T) * 2);
  for (size_t i = 0; i < all.size(); ++i) birth.try_emplace(all[i].id, frameOf[i]);

  LoopedSequence loop;
  loop.frames = T;
  loop.stepsPerFrame = options.stepsPerFrame;
  std::vector<std::vector<LoopSample>> perFrame(static_cast<size_t>(T));
  for (size_t i = 0; i < all.size(); ++i) {
    const int b = birth[all[i].id];
    const int age = frameOf[i] - b;
    if (b < 1 || b > T || age >= T) continue;  // born outside the window (or would meet itself)
    LoopSample s = all[i];
    s.age = float(age);
    perFrame[size_t((frameOf[i] - 1) % T)].push_back(s);
  }
  loop.frameStart.assign(size_t(T) + 1, 0);
  for (int f = 0; f < T; ++f) {
    auto& samples = perFrame[size_t(f)];
    std::sort(samples.begin(), samples.end(),
              [](const LoopSample& a, const LoopSample& b) { return a.id < b.id; });
    loop.frameStart[size_t(f) + 1] = loop.frameStart[size_t(f)] + uint32_t(samples.size());
  }
  loop.samples.reserve(loop.frameStart.back());
  for (auto& samples : perFrame) loop.samples.insert(loop.samples.end(), samples.begin(), samples.end());
  for (const auto& [id, b] : birth) loop.particleCount += (b >= 1 && b <= T) ? 1 : 0;
  return loop;
}

LoopTransition loopTransition(const LoopedSequence& loop, int f) {
  const int g = (f + 1) % loop.frames;
  const LoopSample *a = loop.frame(f), *b = loop.frame(g);
  const size_t na = loop.frameSize(f), nb = loop.frameSize(g);
  LoopTransition t;
  size_t i = 0, j = 0;
  while (i < na || j < nb) {  // both frames are sorted by id
    if (j == nb || (i < na && a[i].id < b[j].id)) {
      ++t.died, ++i;
    } else if (i == na || b[j].id < a[i].id) {
      ++t.born, ++j;
    } else {
      const double d = (Vec3f(a[i].x, a[i].y, a[i].z) - Vec3f(b[j].x, b[j].y, b[j].z)).norm();
      t.meanMove += d;
      t.maxMove = std::max(t.maxMove, d);
      ++t.persisting, ++i, ++j;
    }
  }
  if (t.persisting > 0) t.meanMove /= double(t.persisting);
  return t;
}

}  // namespace kinvis
