#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "semloc/features/extractor.h"
#include "semloc/matching/matcher.h"
#include "semloc/semantic/labels.h"

namespace semloc {

// Segmentation as post-processing: keeps a match only when its two keypoints are
// class-consistent (their label sets intersect). Unlabelled keypoints never pass.
std::vector<cv::DMatch> filterClassConsistent(const std::vector<cv::DMatch>& matches,
                                              const std::vector<LabelSet>& labels0,
                                              const std::vector<LabelSet>& labels1);

// The relocalizer's class rule (2D-3D): a query keypoint may match a landmark only when it
// carries the landmark's class; unlabelled landmarks (class_id -1) never pass.
inline bool landmarkClassConsistent(const LabelSet& query_labels, int landmark_class) {
  return landmark_class >= 0 && hasLabel(query_labels, landmark_class);
}

// Segmentation as pre-processing: for each class in `classes`, matches the keypoints labelled
// with it in image 0 against those labelled with it in image 1 (ratio test within the class),
// and pools the results. A pair found through several classes is kept once (the closest);
// a query keypoint matched to different keypoints through different classes keeps the closest.
// signs0/signs1: Laplacian signs (laplacianSigns), used as by the signed matchDescriptors.
std::vector<cv::DMatch> matchWithinClasses(const Features& f0, const std::vector<LabelSet>& labels0,
                                           const Features& f1, const std::vector<LabelSet>& labels1,
                                           const LabelSet& classes, const MatcherOptions& options,
                                           const std::vector<int8_t>& signs0 = {},
                                           const std::vector<int8_t>& signs1 = {});

}  // namespace semloc
