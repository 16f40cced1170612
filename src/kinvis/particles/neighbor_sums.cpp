// The one neighbour pass of a step: flocking sums, repulsion forces and density for every particle
// (Sec. IV-C, IV-D). Per grid cell, the particles of its 27-cell block are gathered once into a
// contiguous buffer shared by all particles of the cell, then a branch-free loop runs over it.
#include <algorithm>
#include <cmath>
#include <limits>

#include "kinvis/core/parallel.hpp"
#include "kinvis/particles/simulation.hpp"

namespace kinvis {

void NeighborSums::resize(size_t n) {
  for (auto* a : {&fx, &fy, &fz, &wsum, &rx, &ry, &rz, &density, &nearest}) a->resize(n);
}

namespace {

struct Block {
  std::vector<float> x, y, z, dx, dy, dz, mask;
  std::vector<uint32_t> label;
  void clear() {
    for (auto* a : {&x, &y, &z, &dx, &dy, &dz}) a->clear();
    label.clear();
  }
};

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

#pragma omp parallel if (particles_.size() >= kParallelMin)
  {
    Block block;
    std::vector<uint32_t> distinct;
    std::vector<uint8_t> touch;
    std::vector<uint16_t> labelIndex;
#pragma omp for schedule(dynamic, 16)
    for (size_t c = 0; c < cells; ++c) {
      block.clear();
      for (int32_t nc : grid_.neighborCells(c)) {
        if (nc < 0) continue;
        for (uint32_t j = grid_.cellBegin(nc); j < grid_.cellEnd(nc); ++j) {
          block.x.push_back(p.px[j]), block.y.push_back(p.py[j]), block.z.push_back(p.pz[j]);
          block.dx.push_back(p.dx[j]), block.dy.push_back(p.dy[j]), block.dz.push_back(p.dz[j]);
          block.label.push_back(labels_[j]);
        }
      }
      const size_t m = block.x.size();
      // Pad to whole vectors with masked-out entries, so no scalar remainder loop runs.
      constexpr size_t kLanes = 16;
      const size_t padded = (m + kLanes - 1) / kLanes * kLanes;
      for (auto* a : {&block.x, &block.y, &block.z, &block.dx, &block.dy, &block.dz}) a->resize(padded, 0.f);
      block.mask.assign(padded, 1.f);
      std::fill(block.mask.begin() + m, block.mask.end(), 0.f);

      // Do the labels of this cell touch every label in the block? Then no per-pair surface
      // test is needed (the common case away from thin sheets and folds).
      distinct.clear();
      for (uint32_t l : block.label)
        if (std::find(distinct.begin(), distinct.end(), l) == distinct.end()) distinct.push_back(l);
      const size_t nd = distinct.size();
      touch.assign(nd * nd, 2);  // 2 = not asked
      bool allTouch = true;
      for (uint32_t i = grid_.cellBegin(c); i < grid_.cellEnd(c); ++i) {
        const size_t a = std::find(distinct.begin(), distinct.end(), labels_[i]) - distinct.begin();
        if (touch[a * nd + a] != 2) continue;
        for (size_t b = 0; b < nd; ++b) {
          const bool t = a == b || domain_->sheetsTouch(distinct[a], distinct[b]);
          touch[a * nd + b] = t;
          allTouch = allTouch && t;
        }
      }
      if (!allTouch) {
        labelIndex.resize(m);
        for (size_t j = 0; j < m; ++j)
          labelIndex[j] = uint16_t(std::find(distinct.begin(), distinct.end(), block.label[j]) -
                                   distinct.begin());
      }

      const float* bx = block.x.data();
      const float* by = block.y.data();
      const float* bz = block.z.data();
      const float* bdx = block.dx.data();
      const float* bdy = block.dy.data();
      const float* bdz = block.dz.data();
      float* mask = block.mask.data();
      for (uint32_t i = grid_.cellBegin(c); i < grid_.cellEnd(c); ++i) {
        if (!allTouch) {
          const size_t li = std::find(distinct.begin(), distinct.end(), labels_[i]) - distinct.begin();
          for (size_t j = 0; j < m; ++j) mask[j] = touch[li * nd + labelIndex[j]];  // padding stays 0
        }
        const float xi = p.px[i], yi = p.py[i], zi = p.pz[i];
        float fx = 0, fy = 0, fz = 0, ws = 0, rx = 0, ry = 0, rz = 0, dens = 0;
        float nearest2 = std::numeric_limits<float>::infinity();
#pragma omp simd reduction(+ : fx, fy, fz, ws, rx, ry, rz, dens) reduction(min : nearest2)
        for (size_t j = 0; j < padded; ++j) {
          const float ex = bx[j] - xi, ey = by[j] - yi, ez = bz[j] - zi;
          const float d2 = ex * ex + ey * ey + ez * ez;
          const float live = (d2 > 0.f) ? mask[j] : 0.f;  // excludes the particle itself
          const float inFlock = d2 < flockR2 ? live : 0.f;
          const float inRepel = d2 < repelR2 ? live : 0.f;
          const float dist = std::sqrt(d2);
          const float w = inFlock * (1.f - dist * invFlockR);
          fx += w * bdx[j], fy += w * bdy[j], fz += w * bdz[j], ws += w;
          const float q = 1.f - d2 * invFlockR2;
          dens += inFlock * q * q;
          const float soft = d2 + soft2;
          const float inv = inRepel * s2 / (soft * std::sqrt(soft));
          rx -= inv * ex, ry -= inv * ey, rz -= inv * ez;
          const float cand = live > 0.f ? d2 : std::numeric_limits<float>::infinity();
          nearest2 = std::min(nearest2, cand);
        }
        sums_.fx[i] = fx, sums_.fy[i] = fy, sums_.fz[i] = fz, sums_.wsum[i] = ws;
        sums_.rx[i] = rx, sums_.ry[i] = ry, sums_.rz[i] = rz;
        sums_.density[i] = dens;
        sums_.nearest[i] = std::sqrt(nearest2);
      }
    }
  }
}

}  // namespace kinvis
