#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace semloc {

struct EssentialRansacOptions {
  double threshold = 1e-3;  // Sampson error in normalised units (pixels / focal length)
  double confidence = 0.99999;
  int max_iterations = 10000;
  uint64_t seed = 0;
};

struct EssentialRansacResult {
  bool success = false;  // some sample gave at least five inliers
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
  std::vector<char> inliers;  // per correspondence, under E
  int num_inliers = 0;
  int iterations = 0;  // samples drawn
};

// Plain RANSAC over the five-point solver (solveEssentialFivePoint), as OpenCV's
// findEssentialMat(RANSAC) runs it: samples of five distinct correspondences from semloc's
// seeded generator; every solution of a sample scored by the number of correspondences whose
// Sampson error is below the threshold; the best kept when it beats the best so far and has at
// least five inliers; the loop stops at the RANSAC bound of the best hypothesis's inlier share
// (ransacSamplesNeeded) or at max_iterations. Scoring a hypothesis stops once it can no longer
// beat the best (the result is the full scoring's). Deterministic for a given seed.
EssentialRansacResult ransacEssential(const std::vector<Eigen::Vector2d>& x0,
                                      const std::vector<Eigen::Vector2d>& x1,
                                      const EssentialRansacOptions& options);

// Whether x0 <-> x1 is an inlier of E: Sampson error below `threshold`, compared squared.
bool isSampsonInlier(const Eigen::Matrix3d& E, const Eigen::Vector2d& x0, const Eigen::Vector2d& x1,
                     double threshold);

}  // namespace semloc
