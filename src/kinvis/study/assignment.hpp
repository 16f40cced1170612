#pragma once
// Counterbalanced assignment of the depth study (Sec. VII): each participant sees every data set
// exactly once, in one condition; conditions rotate Latin-square style, so within a participant
// each condition covers an equal share of the data sets (within one when the count does not
// divide), and across each block of C participants every data set is seen once in every
// condition. The order of a participant's trials is shuffled per participant.
#include <cstdint>
#include <string>
#include <vector>

namespace kinvis {

/// One trial: which data set (index into the study's list) in which condition (index).
struct AssignedTrial {
  int dataset = 0;
  int condition = 0;
};

/// The trials of every participant, in presentation order.
struct StudyAssignment {
  int datasets = 0, conditions = 0;
  std::vector<std::vector<AssignedTrial>> participants;  ///< [participant][trial]
};

/// Latin-square rotation: participant p sees data set d in condition (pi(d) + p) mod C, pi a
/// seeded permutation of the data sets; the trial order is a seeded shuffle per participant.
StudyAssignment makeAssignment(int participants, int datasets, int conditions, uint64_t seed);

}  // namespace kinvis
