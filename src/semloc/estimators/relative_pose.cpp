#include "semloc/estimators/relative_pose.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "semloc/util/error.h"

namespace semloc {

void RelativePoseOptions::Check() const {
  require(threshold_px > 0, "relative pose: threshold must be > 0");
  require(confidence > 0 && confidence < 1, "relative pose: confidence must be in (0, 1)");
  require(max_iterations > 0, "relative pose: max_iterations must be > 0");
  require(min_matches >= 5, "relative pose: min_matches must be >= 5");
}

RelativePoseResult estimateRelativePose(const std::vector<Eigen::Vector2d>& x0,
                                        const std::vector<Eigen::Vector2d>& x1, double mean_focal,
                                        const RelativePoseOptions& options) {
  options.Check();
  require(x0.size() == x1.size(), "relative pose: correspondence lists differ in size");
  require(mean_focal > 0, "relative pose: focal length must be > 0");
  RelativePoseResult r;
  r.inliers.assign(x0.size(), 0);
  if (static_cast<int>(x0.size()) < options.min_matches) return r;
  std::vector<cv::Point2d> p0(x0.size()), p1(x1.size());
  for (size_t i = 0; i < x0.size(); ++i) {
    p0[i] = {x0[i].x(), x0[i].y()};
    p1[i] = {x1[i].x(), x1[i].y()};
  }
  cv::Mat mask;
  cv::Mat E;
  try {
    E = cv::findEssentialMat(p0, p1, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC, options.confidence,
                             options.threshold_px / mean_focal, options.max_iterations, mask);
  } catch (const cv::Exception&) {
    return r;  // degenerate input
  }
  if (E.empty() || E.rows < 3) return r;
  // findEssentialMat may stack several solutions; the first is the best-scoring.
  E = E.rowRange(0, 3).clone();
  cv::Mat R, t;
  cv::Mat pose_mask = mask.clone();
  const int good = cv::recoverPose(E, p0, p1, cv::Mat::eye(3, 3, CV_64F), R, t, pose_mask);
  if (good <= 0) return r;
  cv::cv2eigen(R, r.R);
  Eigen::Vector3d tv;
  cv::cv2eigen(t, tv);
  r.t = tv.normalized();
  cv::cv2eigen(E, r.E);
  for (size_t i = 0; i < x0.size(); ++i) r.inliers[i] = mask.at<uchar>(static_cast<int>(i)) != 0;
  r.num_inliers = cv::countNonZero(mask);
  r.success = r.R.allFinite() && r.t.allFinite();
  return r;
}

}  // namespace semloc
