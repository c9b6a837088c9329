#pragma once

#include <opencv2/core.hpp>

namespace semloc {

// Intersection over union of two boxes (0 when they do not overlap or either is empty).
double boxIou(const cv::Rect2f& a, const cv::Rect2f& b);

}  // namespace semloc
