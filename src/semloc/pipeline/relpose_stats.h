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
  // Medians over every pair (heading: those that are not rotation-only), a pair without an
  // estimate counting as the worst error (kWorstRotationDeg, kWorstHeadingDeg); 0 when none.
  double median_all_rotation_deg = 0, median_all_heading_deg = 0;
};

// The error a pair without an estimate counts as in the medians over all pairs.
inline constexpr double kWorstRotationDeg = 180.0;
inline constexpr double kWorstHeadingDeg = 90.0;

RelposeGroupStats relposeGroupStats(const std::vector<const TwoViewEvaluation*>& pairs);

}  // namespace semloc
