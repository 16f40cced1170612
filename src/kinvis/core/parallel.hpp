#pragma once
#include <cstddef>
// Thread control. Parallel loops are plain `#pragma omp parallel for` with static schedules; every
// loop writes only the element it owns, so results do not depend on the thread count.
namespace kinvis {

/// Sets the number of worker threads (0 = all cores).
void setThreadCount(int threads);
/// Number of worker threads parallel loops use.
int threadCount();

}  // namespace kinvis

namespace kinvis {
/// Loops over fewer elements than this run on one thread: waking the team costs more than it saves.
inline constexpr size_t kParallelMin = 4096;
}  // namespace kinvis
