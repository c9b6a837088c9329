#pragma once

#include <vector>

#include "semloc/pipeline/two_view.h"

namespace semloc {

// Relative-pose statistics of a group of evaluated pairs: the translation or the rotation-only
// pairs of a `semloc relpose` job, or the pairs of one sequence and mode of the relative-pose
// experiment (all of them, or those of one kind).
struct RelposeGroupStats {
  int pairs = 0, estimated = 0, accurate = 0;
  // Over the estimated pairs (heading: those that are not rotation-only); 0 when there are none.
  double mean_rotation_deg = 0, median_rotation_deg = 0;
  double mean_heading_deg = 0, median_heading_deg = 0;
  double mean_correct_ratio = 0;  // over all pairs; 0 when there are none
};

RelposeGroupStats relposeGroupStats(const std::vector<const TwoViewEvaluation*>& pairs);

}  // namespace semloc
