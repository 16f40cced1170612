#include "kinvis/study/assignment.hpp"

#include <numeric>
#include <utility>

#include "kinvis/core/error.hpp"
#include "kinvis/core/rng.hpp"

namespace kinvis {

namespace {
void shuffle(std::vector<int>& v, Rng& rng) {
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}
}  // namespace

StudyAssignment makeAssignment(int participants, int datasets, int conditions, uint64_t seed) {
  KINVIS_CHECK(participants > 0 && datasets > 0 && conditions > 0, "empty study");
  StudyAssignment a;
  a.datasets = datasets;
  a.conditions = conditions;
  // pi spreads the conditions over the data sets at random, so "condition of data set d for
  // participant 0" is not simply d mod C.
  std::vector<int> pi(static_cast<size_t>(datasets));
  std::iota(pi.begin(), pi.end(), 0);
  Rng rng(seed, 0, 0xa551);
  shuffle(pi, rng);
  for (int p = 0; p < participants; ++p) {
    std::vector<int> order(static_cast<size_t>(datasets));
    std::iota(order.begin(), order.end(), 0);
    Rng orderRng(seed, uint64_t(p) + 1, 0xa552);
    shuffle(order, orderRng);
    std::vector<AssignedTrial> trials;
    for (int d : order) trials.push_back({d, (pi[size_t(d)] + p) % conditions});
    a.participants.push_back(std::move(trials));
  }
  return a;
}

}  // namespace kinvis
