#include "viewer/ptf_rebuilder.hpp"

#include <exception>

#include "kinvis/core/timer.hpp"
#include "kinvis/particles/simulation.hpp"

namespace kinvis::app {

PtfRebuilder::PtfRebuilder() : thread_([this] { run(); }) {}

PtfRebuilder::~PtfRebuilder() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queued_.reset();
  }
  wake_.notify_all();
  thread_.join();
}

void PtfRebuilder::request(std::shared_ptr<const VolumeDomain> base, ParticleTransferFunction ptf,
                           size_t particles, uint64_t seed, long session) {
  {
    std::lock_guard lock(mutex_);
    queued_ = Request{std::move(base), std::move(ptf), particles, seed, session};
  }
  wake_.notify_all();
}

std::optional<BuiltPtf> PtfRebuilder::take() {
  std::lock_guard lock(mutex_);
  std::optional<BuiltPtf> out = std::move(done_);
  done_.reset();
  return out;
}

bool PtfRebuilder::busy() const {
  std::lock_guard lock(mutex_);
  return running_ || queued_.has_value();
}

void PtfRebuilder::waitIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] { return !running_ && !queued_; });
}

void PtfRebuilder::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [&] { return stopping_ || queued_.has_value(); });
    if (stopping_) break;
    Request r = std::move(*queued_);
    queued_.reset();
    running_ = true;
    lock.unlock();
    BuiltPtf built;
    built.session = r.session;
    Stopwatch watch;
    try {
      std::shared_ptr<const VolumeDomain> domain = r.base->withPtf(std::move(r.ptf));
      built.sites = domain->spawnSites(Simulation::spawnSiteCount(r.particles), r.seed);
      built.domain = std::move(domain);
    } catch (const std::exception& e) {
      built.error = e.what();
    }
    built.seconds = watch.seconds();
    lock.lock();
    done_ = std::move(built);  // a newer result replaces one not taken yet
    running_ = false;
    if (!queued_) idle_.notify_all();
  }
  running_ = false;
  idle_.notify_all();
}

}  // namespace kinvis::app
