#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "semloc/semantic/box_iou.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// Greedy non-maximum suppression: boxes by descending score (ties: input order); a box is
// dropped when its IoU with a kept box (of the same class unless class_agnostic) exceeds
// `iou`. The result is in that order.
std::vector<Detection> nonMaximumSuppression(std::vector<Detection> detections, double iou,
                                             bool class_agnostic = false);

}  // namespace semloc
