#pragma once
// Looped particle sequences (Sec. V-A, Fig. 12). A loop of T frames is cut from a longer run:
// every particle born inside a window of T frames is kept, and each of its frames is drawn at
// loop frame (frame - windowStart) mod T. Particles born before the window are dropped; those
// still alive at its end wrap around to the start, so with lifetimes shorter than T the last loop
// frame flows into the first without a jump, and each loop frame holds about the live budget.
#include <cstdint>
#include <vector>

#include "kinvis/particles/simulation.hpp"

namespace kinvis {

/// One particle in one loop frame.
struct LoopSample {
  float x, y, z;     ///< world position
  float dx, dy, dz;  ///< unit direction of motion
  float nx, ny, nz;  ///< unit surface normal (volume: gradient direction)
  int32_t face;      ///< surface: triangle; volume: -1
  float u, v;        ///< surface: barycentric weights of vertices 1 and 2 of `face`
  float iso;         ///< volume: the particle's isovalue; surface: 0
  uint32_t id;       ///< stable particle id (the same in every frame of its life)
  float age;         ///< frames since the particle was born, in [0, T)
};

/// A looped sequence: the samples of frame f are samples[frameStart[f], frameStart[f+1]).
struct LoopedSequence {
  int frames = 0;                   ///< T
  int stepsPerFrame = 1;            ///< simulation steps between frames
  std::vector<uint32_t> frameStart; ///< frames + 1 offsets into samples
  std::vector<LoopSample> samples;  ///< grouped by frame, ordered by id inside a frame
  size_t particleCount = 0;         ///< distinct particles in the loop

  /// Samples in frame f.
  size_t frameSize(int f) const { return frameStart[size_t(f) + 1] - frameStart[size_t(f)]; }
  /// First sample of frame f.
  const LoopSample* frame(int f) const { return samples.data() + frameStart[size_t(f)]; }
};

/// How a loop is recorded.
struct LoopOptions {
  int frames = 64;        ///< T, loop length in frames
  int stepsPerFrame = 1;  ///< simulation steps between frames
  int warmupSteps = 200;  ///< steps run before the window, so the flow is established
};

/// The largest mean lifetime (steps) that keeps every lifetime, drawn uniformly in
/// [0.5, 1.5] x mean, shorter than the loop (the condition of Sec. V-A).
float maxLoopLifetime(const LoopOptions& options);

/// Runs the simulation through warm-up and two loop lengths and folds the particles born in the
/// window into a loop. Throws std::invalid_argument unless the simulation's lifetime is
/// positive and at most maxLoopLifetime(options).
LoopedSequence recordLoop(Simulation& simulation, const LoopOptions& options);

/// What changes from loop frame f to frame (f + 1) mod T: the seam is f = T - 1.
struct LoopTransition {
  size_t persisting = 0;  ///< ids in both frames
  size_t born = 0;        ///< ids only in the later frame
  size_t died = 0;        ///< ids only in the earlier frame
  double meanMove = 0;    ///< mean world distance a persisting particle moved
  double maxMove = 0;     ///< largest such distance
};

/// Compares loop frame f with the next (wrapping at the end).
LoopTransition loopTransition(const LoopedSequence& loop, int f);

/// Direction consistency (DESIGN.md, as SimulationMetrics::directionConsistency) of loop frame f:
/// the mean of d . F / |F| over its samples, F = sum (1 - r / radius) d_j over the other samples
/// within `radius` (world units; the simulation's flocking radius) whose normals agree in sign.
/// Random directions: 0; one flow: 1.
double loopDirectionConsistency(const LoopedSequence& loop, int f, float radius);
/// The mean of loopDirectionConsistency over every frame of the loop.
double loopDirectionConsistency(const LoopedSequence& loop, float radius);

/// Rank of a particle in [0, 1) from its id: density level l keeps ranks below levelDensity(l),
/// so each level's particles are a subset of the previous level's (Praun et al.'s nesting).
float levelRank(uint32_t id);
/// Fraction of the particles kept by density level l (1, 1/2, 1/4, ...).
float levelDensity(int level);

}  // namespace kinvis
