#pragma once
// What particles live on (DESIGN.md "Domain"): a triangle mesh or the level sets of a volume.
// The rules are written once against this interface; each call works on all particles at once.
#include <cstdint>
#include <memory>
#include <vector>

#include "kinvis/core/rng.hpp"
#include "kinvis/core/types.hpp"
#include "kinvis/particles/particle_set.hpp"

namespace kinvis {

/// A place where a particle may be born: a world position plus the domain's own location
/// (surface: face and barycentric u, v; volume: face = -1 and u = the isovalue there).
struct SpawnSite {
  Vec3f position;
  int32_t face = -1;
  float u = 0, v = 0;
};

/// Which particles lie on one connected piece of surface near each other, at one interaction
/// radius (Sec. IV-G). Made by Domain::sheets and immutable: simulations sharing a domain each
/// hold their own, and nothing a simulation does changes the domain.
class Sheets {
 public:
  virtual ~Sheets() = default;
  /// Labels each slot so that particles with equal labels lie on one connected piece of surface
  /// near each other. Called after advance.
  virtual void label(const ParticleSet& particles, std::vector<uint32_t>& labels) const = 0;
  /// Whether two labels may be surface neighbours within the radius (equal labels always are).
  virtual bool touch(uint32_t a, uint32_t b) const = 0;
};

/// Interface of SurfaceDomain and VolumeDomain. Every member is const and keeps no state between
/// calls (the filling line field of a surface or volume is made once, on first use, under
/// std::call_once, and never changes), so one domain may serve any number of simulations on any
/// threads.
class Domain {
 public:
  virtual ~Domain() = default;

  /// Box around every point a particle can reach, world units.
  virtual Box3 bounds() const = 0;
  /// Area of the surface particles spread over, world units squared (sets the mean spacing).
  virtual double area() const = 0;

  /// `count` sites spread uniformly by area over where particles may live (volume: weighted
  /// by the particle transfer function), deterministic in `seed`.
  virtual std::vector<SpawnSite> spawnSites(size_t count, uint64_t seed) const = 0;
  /// Puts slot i at a site (jittered locally by rng), with a random unit tangent direction.
  /// Sets position, direction, face, u, v and iso; leaves id, age and lifetime alone.
  virtual void place(ParticleSet& particles, size_t i, const SpawnSite& site, Rng& rng) const = 0;

  /// Fills the local frame (normal, first principal direction, curvatures) of every slot.
  virtual void sampleFrames(const ParticleSet& particles, LocalFrames& frames) const = 0;
  /// Moves every slot `distance` world units along its direction, staying on its surface
  /// (Sec. IV-A); directions are kept unit and tangent at the new position.
  virtual void advance(ParticleSet& particles, float distance) const = 0;

  /// The surface-neighbour structure for interaction radius `radius`, world units.
  virtual std::shared_ptr<const Sheets> sheets(float radius) const = 0;

  /// Distance of slot i from its surface, world units (mesh: from its own triangle, an upper
  /// bound of the distance to the mesh; volume: |f(p) - iso| / |grad f|).
  virtual double surfaceDistance(const ParticleSet& particles, size_t i) const = 0;
  /// Whether slot i may live on this domain where it is (volume: the PTF is > 0 at its
  /// isovalue). Simulation::setDomain respawns the slots a new domain does not admit.
  virtual bool admits(const ParticleSet& /*particles*/, size_t /*i*/) const { return true; }
};

}  // namespace kinvis
