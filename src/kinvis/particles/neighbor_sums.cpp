// The one neighbour pass of a step: flocking sums, repulsion forces and density for every particle
// (Sec. IV-C, IV-D). Per grid cell, the particles of its 27-cell block are gathered once into a
// contiguous buffer shared by all particles of the cell, then a branch-free loop runs over it.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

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

float sumOf(Floats v) {
  v += __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7);
  v += __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11);
  v += __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13);
  v += __builtin_shufflevector(v, v, 1, 0, 3, 2, 5, 4, 7, 6, 9, 8, 11, 10, 13, 12, 15, 14);
  return v[0];
}

float minOf(Floats v) {
  float m = v[0];
  for (size_t l = 1; l < kLanes; ++l) m = std::min(m, v[l]);
  return m;
}

// 1 / sqrt(x) for x > 0: the classic bit-level estimate refined by three Newton steps, to within
// a few float roundings (the extensions have no vector square root).
Floats inverseSqrt(Floats x) {
  Ints bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits = 0x5f375a86 - (bits >> 1);
  Floats y;
  std::memcpy(&y, &bits, sizeof y);
  const Floats half = 0.5f * x;
  for (int step = 0; step < 3; ++step) y = y * (1.5f - half * y * y);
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

  // The distinct labels of each cell, once per step (particles of a cell mostly share one or two
  // patches), so the per-block label work below is over a few labels, not every particle.
  cellLabelStart_.resize(cells + 1);
  cellLabels_.clear();
  for (size_t c = 0; c < cells; ++c) {
    cellLabelStart_[c] = uint32_t(cellLabels_.size());
    uint32_t last = ~0u;
    for (uint32_t j = grid_.cellBegin(c); j < grid_.cellEnd(c); ++j) {
      const uint32_t l = labels_[j];
      if (l == last) continue;
      last = l;
      if (std::find(cellLabels_.begin() + cellLabelStart_[c], cellLabels_.end(), l) == cellLabels_.end())
        cellLabels_.push_back(l);
    }
  }
  cellLabelStart_[cells] = uint32_t(cellLabels_.size());

#pragma omp parallel if (particles_.size() >= kParallelMin)
  {
    Block block;
    std::vector<uint32_t> distinct;
    std::vector<uint8_t> touch;
    std::vector<uint16_t> labelIndex;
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
      // Labels of the block, and whether every label of this cell touches all of them: then no
      // per-pair surface test is needed (the common case away from thin sheets and folds).
      distinct.clear();
      size_t m = 0;
      for (const NeighborGrid::Row& row : grid_.neighborRows(c)) {
        m += grid_.cellBegin(row.last) - grid_.cellBegin(row.first);
        for (uint32_t k = cellLabelStart_[row.first]; k < cellLabelStart_[row.last]; ++k)
          if (std::find(distinct.begin(), distinct.end(), cellLabels_[k]) == distinct.end())
            distinct.push_back(cellLabels_[k]);
      }
      const size_t nd = distinct.size();
      touch.assign(nd * nd, 2);  // 2 = not asked
      bool allTouch = true;
      for (uint32_t k = cellLabelStart_[c]; k < cellLabelStart_[c + 1]; ++k) {
        const size_t a = std::find(distinct.begin(), distinct.end(), cellLabels_[k]) - distinct.begin();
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
        if (!allTouch) {
          labelIndex.resize(at + len);
          for (uint32_t j = 0; j < len; ++j)
            labelIndex[at + j] = uint16_t(std::find(distinct.begin(), distinct.end(), labels_[b0 + j]) -
                                          distinct.begin());
        }
        at += len;
      }
      for (auto* a : {&block.x, &block.y, &block.z, &block.dx, &block.dy, &block.dz})
        std::fill(a->begin() + m, a->begin() + padded, 0.f);
      // Repulsion charges: 1 unless the density rule weights curvature (x 1 is exact, so the
      // uncharged sums are the same bits as without charges). A charge q also widens the
      // particle's repulsion radius by sqrt(q) (Simulation caps q so that stays inside a cell).
      std::fill(block.charge.begin() + (charged ? m : 0), block.charge.begin() + padded, 1.f);
      std::fill(block.mask.begin(), block.mask.begin() + m, 1.f);
      std::fill(block.mask.begin() + m, block.mask.begin() + padded, 0.f);

      const float* bx = block.x.data();
      const float* by = block.y.data();
      const float* bz = block.z.data();
      const float* bdx = block.dx.data();
      const float* bdy = block.dy.data();
      const float* bdz = block.dz.data();
      const float* bq = block.charge.data();
      float* mask = block.mask.data();
      for (uint32_t i = grid_.cellBegin(c); i < grid_.cellEnd(c); ++i) {
        if (!allTouch) {
          const size_t li = std::find(distinct.begin(), distinct.end(), labels_[i]) - distinct.begin();
          for (size_t j = 0; j < m; ++j) mask[j] = touch[li * nd + labelIndex[j]];  // padding stays 0
        }
        const Floats xi = broadcast(p.px[i]), yi = broadcast(p.py[i]), zi = broadcast(p.pz[i]);
        const Floats zero{}, infinity = broadcast(std::numeric_limits<float>::infinity());
        Floats fx{}, fy{}, fz{}, ws{}, rx{}, ry{}, rz{}, dens{}, nearest2 = infinity;
        for (size_t j = 0; j < padded; j += kLanes) {  // blocks are padded to whole vectors
          const Floats ex = load(bx + j) - xi, ey = load(by + j) - yi, ez = load(bz + j) - zi;
          const Floats d2 = ex * ex + ey * ey + ez * ez;
          const Floats live = d2 > zero ? load(mask + j) : zero;  // excludes the particle itself
          const Floats inFlock = d2 < flockR2 ? live : zero;
          // A charged particle repels out to its own target spacing (radius x sqrt(charge)).
          const Floats inRepel = d2 < repelR2 * load(bq + j) ? live : zero;
          // One root serves both kernels: with soft = d2 + soft2, d2 / sqrt(soft) is the distance
          // to within soft2 / (2 d2) relative (5e-5 at one spacing), and s2 / soft^1.5 is the
          // softened inverse-square force.
          const Floats invRoot = inverseSqrt(d2 + soft2);
          const Floats w = inFlock * (1.f - d2 * invRoot * invFlockR);
          fx += w * load(bdx + j), fy += w * load(bdy + j), fz += w * load(bdz + j), ws += w;
          const Floats q = 1.f - d2 * invFlockR2;
          dens += inFlock * q * q;
          const Floats inv = inRepel * load(bq + j) * s2 * invRoot * invRoot * invRoot;
          rx -= inv * ex, ry -= inv * ey, rz -= inv * ez;
          nearest2 = live > zero && d2 < nearest2 ? d2 : nearest2;
        }
        sums_.fx[i] = sumOf(fx), sums_.fy[i] = sumOf(fy), sums_.fz[i] = sumOf(fz), sums_.wsum[i] = sumOf(ws);
        sums_.rx[i] = sumOf(rx), sums_.ry[i] = sumOf(ry), sums_.rz[i] = sumOf(rz);
        sums_.density[i] = sumOf(dens);
        sums_.nearest[i] = std::sqrt(minOf(nearest2));
      }
    }
  }
}

}  // namespace kinvis
