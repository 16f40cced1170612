#include "kinvis/core/parallel.hpp"

#include <omp.h>

namespace kinvis {

void setThreadCount(int threads) { omp_set_num_threads(threads > 0 ? threads : omp_get_num_procs()); }
int threadCount() { return omp_get_max_threads(); }

}  // namespace kinvis
