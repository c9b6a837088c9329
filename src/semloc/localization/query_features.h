#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "semloc/features/extractor.h"
#include "semloc/localization/localization_mode.h"
#include "semloc/semantic/classes.h"
#include "semloc/semantic/detections.h"
#include "semloc/semantic/labels.h"

namespace semloc {

// The query image's features with their semantic labels, split into the mode's match sets.
struct QueryFeatures {
  Features features;
  std::vector<LabelSet> labels;  // per keypoint: classes of the boxes containing it
  std::vector<int> primary;      // keypoints of the first match set
  std::vector<int> additions;    // keypoints the fallback may add (unlabelled ones)

  bool anyToMatch() const { return features.size() > 0 && primary.size() + additions.size() > 0; }
};

// The class bits of the static and movable classes, from the map's class set.
struct ClassMasks {
  LabelSet statik, movable;
};

// The mask where the mode detects query features (empty = whole image), from the query's
// detections (already clipped to the image).
cv::Mat queryMask(ModeStrategy::Mask rule, const std::vector<Detection>& detections, cv::Size size,
                  const ClassMasks& classes);

// Splits keypoints by their labels into the mode's first match set and the fallback's
// additions.
void splitMatchSets(ModeStrategy::Primary rule, const ClassMasks& classes, QueryFeatures& q);

// The weight of each keypoint's word in retrieval (ModeStrategy::retrieve_weighted): keypoints
// in movable-class boxes weigh movable_weight, the others 1; empty (unweighted) for other modes
// and for queries with no keypoint in a movable box or with every weight 0.
std::vector<float> retrievalWeights(const QueryFeatures& query, const ModeStrategy& mode,
                                    const ClassMasks& classes, double movable_weight);

// Stage 1 of the relocalizer: features inside the mode's mask, their labels and match sets.
// An all-zero mask extracts nothing.
QueryFeatures extractQueryFeatures(const cv::Mat& gray, const std::vector<Detection>& detections,
                                   const FeatureExtractor& extractor, const ModeStrategy& mode,
                                   const ClassMasks& classes);

}  // namespace semloc
