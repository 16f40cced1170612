#include "viewer/sim_worker.hpp"

#include <exception>

#include "kinvis/core/parallel.hpp"
#include "kinvis/core/timer.hpp"

namespace kinvis::app {

SimulationWorker::SimulationWorker(std::unique_ptr<Simulation> sim, int threads, bool paused)
    : sim_(std::move(sim)),
      threads_(threads),
      paused_(paused),
      back_(std::make_unique<SimSnapshot>()),
      ready_(std::make_unique<SimSnapshot>()) {
  publish();  // the first frame has something to draw
  thread_ = std::thread([this] { run(); });
}

SimulationWorker::~SimulationWorker() {
  stop();
}

std::unique_ptr<Simulation> SimulationWorker::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  return std::move(sim_);
}

void SimulationWorker::post(Change change) {
  {
    std::lock_guard lock(mutex_);
    changes_.push_back(std::move(change));
  }
  wake_.notify_all();
}

void SimulationWorker::setPaused(bool paused) {
  paused_ = paused;
  wake_.notify_all();
}

void SimulationWorker::requestSteps(int n) {
  {
    std::lock_guard lock(mutex_);
    pendingSteps_ += n;
  }
  wake_.notify_all();
}

void SimulationWorker::waitIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] {
    return stopping_ || (changes_.empty() && pendingSteps_ == 0 && (isIdle_ || !paused_));
  });
}

bool SimulationWorker::takeLatest(std::unique_ptr<SimSnapshot>& front) {
  std::lock_guard lock(mutex_);
  if (!fresh_) return false;
  if (!front) front = std::make_unique<SimSnapshot>();
  std::swap(front, ready_);
  fresh_ = false;
  return true;
}

std::string SimulationWorker::takeError() {
  std::lock_guard lock(mutex_);
  std::string e;
  std::swap(e, error_);
  return e;
}

void SimulationWorker::publish() {
  // Fill the back buffer without the lock (only this thread touches it), then swap it in.
  sim_->refreshFrames();
  back_->particles = sim_->particles();
  back_->frames = sim_->frames();
  back_->density = sim_->neighbors().density;
  back_->density.resize(back_->particles.size(), 0.0f);
  back_->step = sim_->stepCount();
  std::lock_guard lock(mutex_);
  std::swap(back_, ready_);
  fresh_ = true;
  dirty_ = false;
}

void SimulationWorker::run() {
  setThreadCount(threads_);
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    while (!changes_.empty()) {
      Change change = std::move(changes_.front());
      changes_.pop_front();
      lock.unlock();
      try {
        change(sim_);
      } catch (const std::exception& e) {
        lock.lock();
        error_ = e.what();
        lock.unlock();
      }
      lock.lock();
      dirty_ = true;
    }
    const bool step = pendingSteps_ > 0 || !paused_;
    if (!step) {
      if (dirty_) {
        lock.unlock();
        publish();
        lock.lock();
        continue;  // a change may have arrived meanwhile
      }
      isIdle_ = true;
      idle_.notify_all();
      wake_.wait(lock,
                 [&] { return stopping_ || !changes_.empty() || pendingSteps_ > 0 || !paused_; });
      isIdle_ = false;
      continue;
    }
    if (pendingSteps_ > 0) --pendingSteps_;
    const bool lastRequested = pendingSteps_ == 0 && paused_;
    const bool rendererWaiting = !fresh_;
    lock.unlock();
    try {
      Stopwatch watch;
      sim_->step();
      steppingSeconds_ = steppingSeconds_ + watch.seconds();
      ++steps_;
      dirty_ = true;
      // Copy a state only when the renderer took the last one, or the requested steps are done.
      if (rendererWaiting || lastRequested) publish();
    } catch (const std::exception& e) {
      lock.lock();
      error_ = e.what();
      paused_ = true;
      lock.unlock();
    }
    lock.lock();
    if (changes_.empty() && pendingSteps_ == 0) idle_.notify_all();
  }
  isIdle_ = true;
  idle_.notify_all();
}

}  // namespace kinvis::app
