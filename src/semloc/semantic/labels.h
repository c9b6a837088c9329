#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "semloc/semantic/detections.h"

namespace semloc {

// A keypoint's labels: the set of classes of all boxes containing it, as a bit mask over class
// ids (bit i = class id i). Boxes may overlap, so a keypoint can carry several labels.
using LabelSet = uint64_t;

inline bool classConsistent(LabelSet a, LabelSet b) { return (a & b) != 0; }
inline bool hasLabel(LabelSet s, int class_id) { return (s >> class_id) & 1u; }

// Labels of a point from the boxes that contain it (restricted to classes in `class_filter`).
LabelSet labelsAt(const cv::Point2f& p, const std::vector<Detection>& detections,
                  uint64_t class_filter = ~uint64_t{0});

std::vector<LabelSet> labelKeypoints(const std::vector<cv::KeyPoint>& keypoints,
                                     const std::vector<Detection>& detections,
                                     uint64_t class_filter = ~uint64_t{0});

// Binary mask (CV_8U, 255 inside) of the union of the boxes whose class is in `class_filter`.
cv::Mat maskFromDetections(const std::vector<Detection>& detections, cv::Size size,
                           uint64_t class_filter = ~uint64_t{0});

// Union mask of the boxes of a single class.
cv::Mat maskForClass(const std::vector<Detection>& detections, cv::Size size, int class_id);

}  // namespace semloc
