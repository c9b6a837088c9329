#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace semloc {

struct RotationEstimate {
  bool success = false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // x1 ~ R x0 (pure rotation)
  std::vector<char> inliers;
  int num_inliers = 0;
};

// Rotation that best aligns bearing vectors (Kabsch / orthogonal Procrustes): argmin sum
// |b1 - R b0|^2 over unit vectors.
Eigen::Matrix3d alignBearings(const std::vector<Eigen::Vector3d>& b0,
                              const std::vector<Eigen::Vector3d>& b1);

// Pure-rotation model in RANSAC on normalised coordinates (2-point minimal samples, seeded),
// inliers where |dehomogenised(R x0) - x1| < threshold, refined on the inliers.
RotationEstimate estimateRotationOnly(const std::vector<Eigen::Vector2d>& x0,
                                      const std::vector<Eigen::Vector2d>& x1, double threshold,
                                      int max_iterations, uint64_t seed);

}  // namespace semloc
