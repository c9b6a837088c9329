#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "semloc/estimators/absolute_pose.h"
#include "semloc/util/random.h"

namespace semloc {

// Per-correspondence trust for estimateAbsolutePoseWeighted (semloc's semantic-weighted
// relocalization, issue 14; the paper's future work: "weighting feature matches based on their
// semantics or lack thereof").
struct WeightedCorrespondences {
  std::vector<double> weights;  // > 0 each: the prior that the correspondence is right
  std::vector<char> movable;    // 1: on a movable object (negative evidence); may be empty
};

struct WeightedPoseOptions {
  // Negative evidence: a hypothesis more than this share of whose inliers are movable is
  // rejected (a moved bag's consistent matches give a pose of the bag, not of the camera).
  // 1 = off.
  double max_movable_share = 1.0;

  void Check() const;  // throws OptionError
};

// The negative-evidence rule: a pose whose support is more than max_movable_share movable
// (never when max_movable_share is 1, "off").
inline bool mostlyMovable(double movable_share, double max_movable_share) {
  return max_movable_share < 1 && movable_share > max_movable_share;
}

struct WeightedPoseResult {
  AbsolutePoseResult pose;
  double score = 0;          // sum of the inliers' weights
  double movable_share = 0;  // share of the inliers marked movable
  int rejected = 0;          // hypotheses rejected as mostly movable
};

// P3P RANSAC with ordered sampling and a weighted score. Correspondences are sorted by weight
// (stable: equal weights keep their order) and sampled PROSAC-like (Chum & Matas 2005): the
// hypothesis set starts at the four most trusted and grows to all of them over
// options.max_iterations samples, each sample taking the newest member of the set and three
// others from it. A hypothesis scores the sum of its inliers' weights; the best-scored one is
// refined as in estimateAbsolutePose. With every weight equal and no movable mark this is
// estimateAbsolutePose itself (the same samples for the same seed).
WeightedPoseResult estimateAbsolutePoseWeighted(const std::vector<Eigen::Vector2d>& pixels,
                                                const std::vector<Eigen::Vector3d>& points_world,
                                                const WeightedCorrespondences& trust,
                                                const Camera& camera,
                                                const AbsolutePoseOptions& options,
                                                const WeightedPoseOptions& weighted);

// The PROSAC growth schedule: for N correspondences, samples of size m and T_N samples in
// all, schedule[n] is the sample (1-based) from which the hypothesis set holds the n most trusted
// correspondences (n = m..N; entries below m are 0). Exposed for its test.
std::vector<int> prosacSchedule(int n_points, int sample_size, int total_samples);

// Every weight the same (then ordered sampling and the weighted score change nothing).
bool equalWeights(const std::vector<double>& weights);

// Correspondence indexes from the most trusted (largest weight) to the least; stable.
std::vector<size_t> trustOrder(const std::vector<double>& weights);

// The PROSAC sample of iteration t (1-based) of size m: the newest member of the growing set
// (prosacSchedule) and m - 1 others from it, or m from all once the schedule is past. `order`
// from trustOrder; idx receives m distinct correspondence indexes (order.size() >= m).
void drawProsacSample(Random& rng, const std::vector<size_t>& order,
                      const std::vector<int>& schedule, int t, int m, size_t* idx);

}  // namespace semloc
