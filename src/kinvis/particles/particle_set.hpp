#pragma once
// Simulation state of every particle, as a structure of arrays with a fixed budget (DESIGN.md).
// 52 bytes per particle; the neighbour search and rules use scratch arrays of their own.
#include <cstdint>
#include <vector>

#include "kinvis/core/types.hpp"

namespace kinvis {

/// All particles. Index i is a slot; the Simulation may reorder slots every step (to keep
/// neighbours close in memory), so use `id` to follow one particle over time.
struct ParticleSet {
  std::vector<float> px, py, pz;  ///< world position
  std::vector<float> dx, dy, dz;  ///< unit direction of motion, tangent to the surface
  std::vector<int32_t> face;      ///< surface: triangle index; volume: -1
  std::vector<float> u, v;        ///< surface: barycentric weights of vertices 1 and 2 of `face`
  std::vector<float> iso;         ///< volume: the isovalue the particle was born on; surface: 0
  std::vector<uint32_t> id;       ///< stable id, unique over the run, never reused
  std::vector<float> age;         ///< steps since birth
  std::vector<float> lifetime;    ///< steps the particle may live before it is respawned

  /// Number of particle slots (all are live: the budget is constant).
  size_t size() const { return px.size(); }
  /// Resizes every array to n slots.
  void resize(size_t n);
  /// Bytes of state per particle (the sum of the array element sizes).
  static constexpr size_t bytesPerParticle() { return 10 * 4 + 3 * 4; }

  /// Position of slot i.
  Vec3f position(size_t i) const { return {px[i], py[i], pz[i]}; }
  /// Direction of slot i.
  Vec3f direction(size_t i) const { return {dx[i], dy[i], dz[i]}; }
  /// Sets the position of slot i.
  void setPosition(size_t i, const Vec3f& p) { px[i] = p.x(), py[i] = p.y(), pz[i] = p.z(); }
  /// Sets the direction of slot i.
  void setDirection(size_t i, const Vec3f& d) { dx[i] = d.x(), dy[i] = d.y(), dz[i] = d.z(); }
  /// Applies the permutation: new slot k takes old slot order[k].
  void permute(const std::vector<uint32_t>& order);
};

/// Local geometry at each particle, filled by Domain::sampleFrames (scratch, one entry per slot).
struct LocalFrames {
  std::vector<float> nx, ny, nz;  ///< unit surface normal (mesh: interpolated; volume: gradient)
  std::vector<float> cx, cy, cz;  ///< unit first principal direction (sign arbitrary)
  std::vector<float> anisotropy;  ///< (|k1| - |k2|) / (|k1| + |k2|), the PCD confidence c_m in [0,1]
  std::vector<float> k1, k2;      ///< principal curvatures, 1/world units, |k1| >= |k2|
  std::vector<float> gradientMagnitude;  ///< volume: |grad f|; surface: 1
  /// Filled only when `wantGuide` is set before sampling (pcd.fill > 0): the smooth line field
  /// that agrees with the first principal direction where defined and fills umbilic and flat
  /// regions (mesh/line_field.hpp; volumes: particles/level_set_line_field.hpp), and its coherence.
  bool wantGuide = false;
  std::vector<float> gx, gy, gz;  ///< unit guide direction (sign arbitrary), tangent
  std::vector<float> guide;       ///< its coherence in [0, 1] (0: no guidance)

  /// Resizes every array to n entries.
  void resize(size_t n);
  /// Normal at slot i.
  Vec3f normal(size_t i) const { return {nx[i], ny[i], nz[i]}; }
  /// First principal direction at slot i.
  Vec3f pcd(size_t i) const { return {cx[i], cy[i], cz[i]}; }
  /// Guide direction at slot i (wantGuide).
  Vec3f guideDirection(size_t i) const { return {gx[i], gy[i], gz[i]}; }
};

}  // namespace kinvis
