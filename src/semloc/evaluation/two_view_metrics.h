#pragma once

#include <Eigen/Core>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/geometry/pose.h"

namespace semloc {

struct CorrectMatchOptions {
  double epipolar_threshold = 5e-4;      // squared symmetric epipolar distance
  double rotation_only_baseline = 0.01;  // |t_gt| below this (metres): rotation-only pair
  double transfer_threshold_px = 2.0;    // rotation-only pairs: transfer error under K R K^-1
};

struct CorrectMatchResult {
  bool rotation_only = false;
  int num_correct = 0;
  std::vector<char> correct;  // per correspondence
  double ratio() const {
    return correct.empty() ? 0.0 : static_cast<double>(num_correct) / correct.size();
  }
};

// Which correspondences agree with the true relative pose T_c1_c0 (metres). x0, x1 are
// normalised undistorted coordinates; cam1 gives the pixel scale of the rotation-only test.
// (The epipolar distance is invariant to the scale of t, so metres or unit t give the same.)
CorrectMatchResult correctMatches(const std::vector<Eigen::Vector2d>& x0,
                                  const std::vector<Eigen::Vector2d>& x1, const Camera& cam1,
                                  const Rigid3& T_c1_c0, const CorrectMatchOptions& options = {});

// Relative-pose errors of an estimate (R, unit t) against the truth (R_gt, t_gt in metres).
struct RelativePoseErrors {
  double rotation_deg = 0;
  double heading_deg = 0;  // folded to min(e, 180 - e); 0 for rotation-only pairs
};
RelativePoseErrors relativePoseErrors(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                      const Rigid3& T_c1_c0_gt);

}  // namespace semloc
