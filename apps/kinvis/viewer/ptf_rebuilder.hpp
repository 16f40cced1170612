#pragma once
// Rebuilds the volume domain for an edited particle transfer function (Sec. IV-D) on a thread of
// its own: the spawn distribution of the new PTF and its spawn sites, over the fields the current
// domain already has (VolumeDomain::withPtf; no derivatives are recomputed). Neither the window
// nor the simulation thread waits for it; the viewer hands the result to the simulation thread,
// which swaps it in between two steps (Simulation::setDomain). The newest request wins: one that
// arrives while a build runs replaces any queued one.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "kinvis/particles/volume_domain.hpp"

namespace kinvis::app {

/// A finished build: the new domain and its spawn sites, or the reason there is none.
struct BuiltPtf {
  std::shared_ptr<const VolumeDomain> domain;  ///< null when the build failed
  std::vector<SpawnSite> sites;                ///< Simulation::spawnSiteCount(particles) sites
  std::string error;                           ///< why it failed (e.g. no level set selected)
  long session = 0;                            ///< the request's session tag
  double seconds = 0;                          ///< wall time of the build
};

/// The background builder.
class PtfRebuilder {
 public:
  PtfRebuilder();
  /// Waits for a running build, then stops the thread.
  ~PtfRebuilder();
  PtfRebuilder(const PtfRebuilder&) = delete;
  PtfRebuilder& operator=(const PtfRebuilder&) = delete;

  /// Queues base.withPtf(ptf) with spawn sites for `particles` particles from `seed`; `session`
  /// comes back with the result, so a result for an input no longer shown can be dropped.
  void request(std::shared_ptr<const VolumeDomain> base, ParticleTransferFunction ptf,
               size_t particles, uint64_t seed, long session);
  /// The newest finished build, if one is waiting.
  std::optional<BuiltPtf> take();
  /// Whether a build is queued or running.
  bool busy() const;
  /// Blocks until no build is queued or running.
  void waitIdle();

 private:
  struct Request {
    std::shared_ptr<const VolumeDomain> base;
    ParticleTransferFunction ptf;
    size_t particles = 0;
    uint64_t seed = 1;
    long session = 0;
  };
  void run();

  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<Request> queued_;
  std::optional<BuiltPtf> done_;
  bool running_ = false, stopping_ = false;
  std::thread thread_;
};

}  // namespace kinvis::app
