#pragma once
// The viewer's simulation thread: it steps at its own rate (or exactly N steps per frame in lock
// step), applies the UI's changes between two steps, and hands the renderer complete states
// through two buffers and a hand-off slot, so a frame never mixes two steps (no tearing) and
// neither side waits for the other.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "kinvis/particles/simulation.hpp"

namespace kinvis::app {

/// One complete simulation state, as the renderer needs it.
struct SimSnapshot {
  ParticleSet particles;
  LocalFrames frames;          ///< at the snapshot's positions
  std::vector<float> density;  ///< NeighborSums::density per slot (the density size mode)
  uint64_t step = 0;           ///< steps run when it was taken
};

/// Runs a Simulation on its own thread.
class SimulationWorker {
 public:
  /// A change run on the worker thread between two steps; it may replace the simulation.
  using Change = std::function<void(std::unique_ptr<Simulation>&)>;

  /// Takes the simulation and starts the thread, paused or running; threads: OpenMP threads of
  /// the steps (0 = all cores).
  SimulationWorker(std::unique_ptr<Simulation> sim, int threads, bool paused);
  /// Stops the thread.
  ~SimulationWorker();
  SimulationWorker(const SimulationWorker&) = delete;
  SimulationWorker& operator=(const SimulationWorker&) = delete;

  /// Queues a change; changes run in order, before the next step.
  void post(Change change);
  /// Pauses (true) or resumes free-running steps.
  void setPaused(bool paused);
  /// Whether free-running steps are paused.
  bool paused() const { return paused_; }
  /// Queues n steps that run even while paused (single step, lock step).
  void requestSteps(int n);
  /// Blocks until every queued change and requested step is done and its state published.
  /// Meant for lock step: while free-running it returns once the queue is empty.
  void waitIdle();
  /// Moves the newest complete state into `front` (swapping buffers); false if none is new.
  bool takeLatest(std::unique_ptr<SimSnapshot>& front);

  /// Steps run so far.
  uint64_t steps() const { return steps_; }
  /// Wall seconds spent inside Simulation::step.
  double steppingSeconds() const { return steppingSeconds_; }
  /// The last error a change or step threw (e.g. a budget too large), cleared by this call.
  std::string takeError();

  /// Stops the thread and returns the simulation (for the metrics at exit).
  std::unique_ptr<Simulation> stop();

 private:
  void run();
  void publish();

  std::unique_ptr<Simulation> sim_;
  int threads_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Change> changes_;
  std::atomic<bool> paused_;
  bool stopping_ = false, isIdle_ = false, dirty_ = true;
  int pendingSteps_ = 0;
  std::unique_ptr<SimSnapshot> back_, ready_;  // back_: worker only; ready_: under mutex_
  bool fresh_ = false;                         // ready_ holds a state the renderer has not taken
  std::atomic<uint64_t> steps_{0};
  std::atomic<double> steppingSeconds_{0};
  std::string error_;
  std::thread thread_;
};

}  // namespace kinvis::app
