#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "semloc/semantic/classes.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// A fixed, distinguishable colour per class id (BGR).
cv::Scalar classColor(int class_id);

// Draws boxes (class colours, with names) onto a BGR image.
void drawDetections(cv::Mat& bgr, const std::vector<Detection>& detections, const ClassSet& classes,
                    cv::Point offset = {0, 0});

// Both images side by side (a left, b right), boxes in class colours, inlier matches in green
// and outliers in red. `inliers` may be empty (all drawn as inliers).
cv::Mat drawMatches(const cv::Mat& gray_a, const std::vector<cv::KeyPoint>& kp_a,
                    const std::vector<Detection>& det_a, const cv::Mat& gray_b,
                    const std::vector<cv::KeyPoint>& kp_b, const std::vector<Detection>& det_b,
                    const std::vector<cv::DMatch>& matches, const std::vector<char>& inliers,
                    const ClassSet& classes);

}  // namespace semloc
