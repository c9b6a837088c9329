#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "semloc/map/sparse_map.h"
#include "semloc/matching/matcher.h"

namespace semloc {

// The map keypoints of one frame that a query may match, those with a landmark (optionally only
// landmarks of some classes), behind the one k-NN matcher (matching/FrameMatcher), built once.
class LandmarkIndex {
 public:
  LandmarkIndex() = default;
  // class_filter: keep landmarks whose class bit is set (unlabelled landmarks never pass);
  // nullopt keeps every landmark. exclude_classes: drop landmarks of these classes (unlabelled
  // landmarks pass), e.g. the movable classes.
  LandmarkIndex(const SparseMap& map, int frame, const std::optional<LabelSet>& class_filter,
                const MatcherOptions& options, const LabelSet& exclude_classes = {});

  // Ratio-test matches of the query rows: queryIdx = query row, trainIdx = map keypoint index
  // of the frame, in query row order. `reverse` (options.mutual): the query rows' FrameMatcher.
  std::vector<cv::DMatch> match(const cv::Mat& query, const FrameMatcher* reverse = nullptr) const;
  bool empty() const { return keypoints_.empty(); }

 private:
  std::vector<int> keypoints_;  // map keypoint index per row of the matcher
  std::unique_ptr<FrameMatcher> matcher_;
};

// The per-class indexes of one frame (per-class ratio test): one LandmarkIndex per class that
// has landmarks in the frame, in class id order.
struct ClassLandmarkIndexes {
  std::vector<int> class_ids;
  std::vector<LandmarkIndex> indexes;  // indexes[i] holds the landmarks of class_ids[i]
};

// Called with each map frame's number once its indexes are built (frame order).
using FrameIndexed = std::function<void(int frame)>;

// The indexes of one map frame, one per class of `classes` (a class bit mask) present in it.
ClassLandmarkIndexes classLandmarkIndexes(const SparseMap& map, int frame, const LabelSet& classes,
                                          const MatcherOptions& options);

// Per map frame, classLandmarkIndexes.
std::vector<ClassLandmarkIndexes> buildClassLandmarkIndexes(const SparseMap& map,
                                                            const LabelSet& classes,
                                                            const MatcherOptions& options,
                                                            const FrameIndexed& indexed = {});

// One LandmarkIndex per map frame (class_filter and exclude_classes as LandmarkIndex's).
std::vector<LandmarkIndex> buildLandmarkIndexes(const SparseMap& map,
                                                const std::optional<LabelSet>& class_filter,
                                                const MatcherOptions& options,
                                                const LabelSet& exclude_classes = {},
                                                const FrameIndexed& indexed = {});

}  // namespace semloc
