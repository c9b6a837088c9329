#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "semloc/semantic/detections.h"
#include "semloc/semantic/label_set.h"

namespace semloc {

// A keypoint's labels: the set of classes of all boxes containing it (LabelSet, a bit set over
// class ids without a size limit). Boxes may overlap, so a keypoint can carry several labels.

inline bool classConsistent(const LabelSet& a, const LabelSet& b) { return a.intersects(b); }
inline bool hasLabel(const LabelSet& s, int class_id) { return s.has(class_id); }

// Labels of a point from the boxes that contain it (restricted to classes in `class_filter`;
// without one, every class).
LabelSet labelsAt(const cv::Point2f& p, const std::vector<Detection>& detections,
                  const std::optional<LabelSet>& class_filter = std::nullopt);

std::vector<LabelSet> labelKeypoints(const std::vector<cv::KeyPoint>& keypoints,
                                     const std::vector<Detection>& detections,
                                     const std::optional<LabelSet>& class_filter = std::nullopt);

// Binary mask (CV_8U, 255 inside) of the union of the boxes whose class is in `class_filter`
// (every box without one).
cv::Mat maskFromDetections(const std::vector<Detection>& detections, cv::Size size,
                           const std::optional<LabelSet>& class_filter = std::nullopt);

// Union mask of the boxes of a single class.
cv::Mat maskForClass(const std::vector<Detection>& detections, cv::Size size, int class_id);

}  // namespace semloc
