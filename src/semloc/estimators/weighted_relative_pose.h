#pragma once

#include <Eigen/Core>
#include <vector>

#include "semloc/estimators/relative_pose.h"

namespace semloc {

// Five-point RANSAC with ordered sampling and a weighted score, the relative-pose counterpart of
// estimateAbsolutePoseWeighted (the relative-pose experiment's `weighted` mode, issue 14: the
// paper's "weighting feature matches based on their semantics or lack thereof" applied to
// five-point RANSAC). weights[i] > 0 is the prior that x0[i] <-> x1[i] is right.
// - Correspondences are sorted by weight (stable) and drawn PROSAC-like (prosacSchedule,
//   drawProsacSample) from semloc's seeded generator (options.seed).
// - Each sample of five gives up to ten essential matrices (from the five-point solver that
//   options.ransac names); each scores the sum of the weights of its inliers (Sampson error below
//   the threshold, as estimateRelativePose's RANSAC); scoring visits the correspondences in trust
//   order and stops once a hypothesis cannot reach the best score. The loop stops at the RANSAC
//   bound of the best hypothesis's share of inliers (ransacSamplesNeeded).
// - The winner goes through poseFromEssential (cheirality, rotation-only, refinement).
// With every weight equal this is estimateRelativePose itself (the same result).
RelativePoseResult estimateRelativePoseWeighted(const std::vector<Eigen::Vector2d>& x0,
                                                const std::vector<Eigen::Vector2d>& x1,
                                                const std::vector<double>& weights,
                                                double mean_focal,
                                                const RelativePoseOptions& options);

}  // namespace semloc
