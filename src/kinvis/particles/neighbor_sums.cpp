// The one neighbour pass of a step: flocking sums, repulsion forces and density for every particle
// (Sec. IV-C, IV-D). Per grid cell, the particles of its 27-cell block are gathered once into a
// contiguous buffer shared by all particles of the cell, then a branch-free loop runs over it.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/simulation.hpp"

namespace kinvis {

void NeighborSums::resize(size_t n) {
  for (auto* a : {&fx, &fy, &fz, &wsum, &rx, &ry, &rz, &density, &nearest}) a->resize(n);
}

namespace {

// One thread's gather buffers for a 27-cell block (grown as needed, never shrunk).
struct Block {
  std::vector<float> x, y, z, dx, dy, dz, mask, charge;
};

// The pair loop works on whole vectors of 16 floats (GCC/Clang vector extensions: one AVX-512
// register, or two or four narrower ones): the sums stay in registers and are reduced once per
// particle by a fixed tree, so the result does not depend on the instruction set.
constexpr size_t kLanes = 16;
using Floats = float __attribute__((vector_size(kLanes * sizeof(float))));
using Ints = int32_t __attribute__((vector_size(kLanes * sizeof(float))));

Floats load(const float* p) {
  Floats v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

Floats broadcast(float x) { return Floats{} + x; }

// Where the padding of a block lies: its squared distance to any particle (~3e24) and the inverse
// powers of that (~1e-37) stay normal floats.
constexpr float kFar = 1e12f;

// Folds the 16 lanes into one by a fixed tree of halvings (the same order on every instruction set).
template <class Op>
float fold(Floats v, Op op) {
  v = op(v, __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7));
  v = op(v, __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11));
  v = op(v, __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13));
  v = op(v, __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14));
  return v[0];
}

float sumOf(Floats v) {
  return fold(v, [](Floats a, Floats b) { return a + b; });
}

float minOf(Floats v) {
  return fold(v, [](Floats a, Floats b) { return a < b ? a : b; });
}

// 1 / sqrt(x) for x > 0: the classic bit-level estimate (within 0.2 %) refined by two Newton
// steps (within 5e-6, then 4e-11: float rounding; the extensions have no vector square root).
Floats inverseSqrt(Floats x) {
  Ints bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits = 0x5f375a86 - (bits >> 1);
  Floats y;
  std::memcpy(&y, &bits, sizeof y);
  const Floats half = 0.5f * x;
  for (int step = 0; step < 2; ++step) y = y * (1.5f - half * y * y);
  return y;
}

}  // namespace

void Simulation::computeNeighbors() {
  const ParticleSet& p = particles_;
  const size_t n = p.size();
  sums_.resize(n);
  const float flockR = options_.flockRadius * spacing_, repelR = options_.repelRadius * spacing_;
  const float flockR2 = flockR * flockR, repelR2 = repelR * repelR, invFlockR = 1.f / flockR;
  const float invFlockR2 = 1.f / flockR2, s2 = spacing_ * spacing_;
  const float soft2 = 1e-4f * s2;  // keeps 1/r^3 finite for coincident particles
  const size_t cells = grid_.cellCount();
  const bool charged = charge_.size() == n;

#pragma omp parallel if (particles_.size() >= kParallelMin)
  {
    Block block;
    // The block's distinct labels, numbered in order of first appearance: local[label] is valid
    // where seen[label] holds this cell's stamp (no clearing between cells).
    std::vector<uint32_t> distinct, seen;
    std::vector<uint16_t> local, labelIndex;
    std::vector<uint8_t> touch, own;
    uint32_t stamp = 0;
    // Direct-mapped cache of Sheets::touch answers: neighbouring cells ask about the same pairs.
    constexpr size_t kCache = 4096;
    std::vector<uint64_t> cacheKey(kCache, ~0ull);
    std::vector<uint8_t> cacheValue(kCache);
    auto touches = [&](uint32_t a, uint32_t b) {
      if (a == b) return true;
      const uint64_t key = (uint64_t(a) << 32) | b;
      const size_t slot = (a * 0x9E3779B1u ^ b * 0x85EBCA77u) & (kCache - 1);
      if (cacheKey[slot] != key) cacheKey[slot] = key, cacheValue[slot] = sheets_->touch(a, b);
      return bool(cacheValue[slot]);
    };
#pragma omp for schedule(dynamic, 16)
    for (size_t c = 0; c < cells; ++c) {
      // Labels of the block, each particle's local label number, and whether every label of this
      // cell touches all of them: then no per-pair surface test is needed (the common case away
      // from thin sheets and folds).
      distinct.clear();
      ++stamp;
      size_t m = 0;
      for (const NeighborGrid::Row& row : grid_.neighborRows(c)) {
        const uint32_t b0 = grid_.cellBegin(row.first), b1 = grid_.cellBegin(row.last);
        if (labelIndex.size() < m + (b1 - b0)) labelIndex.resize(2 * (m + (b1 - b0)));
        for (uint32_t j = b0; j < b1; ++j, ++m) {
          const uint32_t l = labels_[j];
          if (l >= seen.size()) seen.resize(size_t(l) + 1, 0), local.resize(size_t(l) + 1);
          if (seen[l] != stamp) {
            seen[l] = stamp;
            local[l] = uint16_t(std::min<size_t>(distinct.size(), 0xffff));
            distinct.push_back(l);
          }
          labelIndex[m] = local[l];
        }
      }
      const size_t nd = distinct.size();
      bool allTouch = nd == 1;
      if (!allTouch) {
        own.assign(nd, 0);
        for (uint32_t i = grid_.cellBegin(c); i < grid_.cellEnd(c); ++i) own[local[labels_[i]]] = 1;
        touch.assign(nd * nd, 1);  // rows of labels not in this cell are never read
        allTouch = true;
        for (size_t a = 0; a < nd; ++a)
          if (own[a])
            for (size_t b = 0; b < nd; ++b) {
              const bool t = touches(distinct[a], distinct[b]);
              touch[a * nd + b] = t;
              allTouch = allTouch && t;
            }
      }

      // Gather the block's particles into contiguous, padded arrays: each row of the block is one
      // span of slots, so this is at most 9 short copies per array, done in whole vectors (a copy
      // may run past its span; the next span or the padding overwrites the excess).
      const size_t padded = (m + kLanes - 1) / kLanes * kLanes;
      for (auto* a : {&block.x, &block.y, &block.z, &block.dx, &block.dy, &block.dz, &block.mask, &block.charge})
        if (a->size() < padded + kLanes) a->resize(padded + kLanes);
      const float* src[7] = {p.px.data(), p.py.data(), p.pz.data(), p.dx.data(),
                             p.dy.data(), p.dz.data(), charged ? charge_.data() : nullptr};
      float* dst[7] = {block.x.data(),  block.y.data(),  block.z.data(),     block.dx.data(),
                       block.dy.data(), block.dz.data(), block.charge.data()};
      const int arrays = charged ? 7 : 6;
      size_t at = 0;
      for (const NeighborGrid::Row& row : grid_.neighborRows(c)) {
        const uint32_t b0 = grid_.cellBegin(row.first), len = grid_.cellBegin(row.last) - b0;
        for (int a = 0; a < arrays; ++a) {
          uint32_t j = 0;
          for (; j < len && b0 + j + kLanes <= n; j += kLanes) std::memcpy(dst[a] + at + j, src[a] + b0 + j, sizeof(float) * kLanes);
          for (; j < len; ++j) dst[a][at + j] = src[a][b0 + j];  // the end of the arrays
        }
        at += len;
      }
      // Padding lies far outside every radius (and not at distance 0, which marks the particle
      // itself), so the pair loop needs no mask where all labels touch.
      for (auto* a : {&block.x, &block.y, &block.z})
        std::fill(a->begin() + m, a->begin() + padded, kFar);
      for (auto* a : {&block.dx, &block.dy, &block.dz})
        std::fill(a->begin() + m, a->begin() + padded, 0.f);
      if (charged) std::fill(block.charge.begin() + m, block.charge.begin() + padded, 1.f);
      if (!allTouch) std::fill(block.mask.begin() + m, block.mask.begin() + padded, 0.f);

      const float* bx = block.x.data();
      const float* by = block.y.data();
      const float* bz = block.z.data();
      const float* bdx = block.dx.data();
      const float* bdy = block.dy.data();
      const float* bdz = block.dz.data();
      const float* bq = block.charge.data();
      float* mask = block.mask.data();
      // The pair loop, compiled for each case: with or without charges (Simulation's curvature
      // weights), with or without the per-pair surface mask (labels that do not all touch).
      auto pairs = [&](auto isCharged, auto isMasked) {
        constexpr bool kCharged = decltype(isCharged)::value, kMasked = decltype(isMasked)::value;
        for (uint32_t i = grid_.cellBegin(c); i < grid_.cellEnd(c); ++i) {
          if constexpr (kMasked) {
            const size_t li = local[labels_[i]];
            for (size_t j = 0; j < m; ++j) mask[j] = touch[li * nd + labelIndex[j]];  // padding stays 0
          }
          const Floats xi = broadcast(p.px[i]), yi = broadcast(p.py[i]), zi = broadcast(p.pz[i]);
          const Floats zero{};
          Floats fx{}, fy{}, fz{}, ws{}, rx{}, ry{}, rz{}, dens{}, nearest2 = broadcast(kFar);
          for (size_t j = 0; j < padded; j += kLanes) {  // blocks are padded to whole vectors
            const Floats ex = load(bx + j) - xi, ey = load(by + j) - yi, ez = load(bz + j) - zi;
            const Floats d2 = ex * ex + ey * ey + ez * ez;
            Ints live = d2 > zero;  // excludes the particle itself
            if constexpr (kMasked) live &= load(mask + j) > zero;
            const Ints inFlock = live & (d2 < flockR2);
            // A charged particle repels out to its own target spacing (radius x sqrt(charge)).
            Ints inRepel;
            if constexpr (kCharged) inRepel = live & (d2 < repelR2 * load(bq + j));
            else inRepel = live & (d2 < repelR2);
            // One root serves both kernels: with soft = d2 + soft2, d2 / sqrt(soft) is the
            // distance to within soft2 / (2 d2) relative (5e-5 at one spacing), and
            // 1 / soft^1.5 is the softened inverse-square force (times s2, after the sum).
            const Floats invRoot = inverseSqrt(d2 + soft2);
            const Floats w = inFlock ? 1.f - d2 * invRoot * invFlockR : zero;
            fx += w * load(bdx + j), fy += w * load(bdy + j), fz += w * load(bdz + j), ws += w;
            const Floats q = 1.f - d2 * invFlockR2;
            dens += inFlock ? q * q : zero;
            Floats inv = invRoot * invRoot * invRoot;
            if constexpr (kCharged) inv *= load(bq + j);
            inv = inRepel ? inv : zero;
            rx -= inv * ex, ry -= inv * ey, rz -= inv * ez;
            nearest2 = live & (d2 < nearest2) ? d2 : nearest2;
          }
          sums_.fx[i] = sumOf(fx), sums_.fy[i] = sumOf(fy), sums_.fz[i] = sumOf(fz), sums_.wsum[i] = sumOf(ws);
          sums_.rx[i] = s2 * sumOf(rx), sums_.ry[i] = s2 * sumOf(ry), sums_.rz[i] = s2 * sumOf(rz);
          sums_.density[i] = sumOf(dens);
          const float nearest = minOf(nearest2);
          sums_.nearest[i] = nearest < kFar ? std::sqrt(nearest) : std::numeric_limits<float>::infinity();
        }
      };
      using Yes = std::true_type;
      using No = std::false_type;
      if (charged) allTouch ? pairs(Yes{}, No{}) : pairs(Yes{}, Yes{});
      else allTouch ? pairs(No{}, No{}) : pairs(No{}, Yes{});
    }
  }
}

}  // namespace kinvis
