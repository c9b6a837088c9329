#include "semloc/localization/landmark_index.h"

#include <opencv2/core.hpp>

namespace semloc {

namespace {

bool passes(const SparseMap& map, int landmark, const std::optional<LabelSet>& class_filter,
            const LabelSet& exclude_classes) {
  if (landmark < 0) return false;
  const int c = map.landmarks[landmark].class_id;
  if (c >= 0 && exclude_classes.has(c)) return false;
  if (!class_filter) return true;
  return c >= 0 && class_filter->has(c);
}

int descriptorNorm(const SparseMap& map) {
  return map.binaryDescriptors() ? cv::NORM_HAMMING : cv::NORM_L2;
}

}  // namespace

LandmarkIndex::LandmarkIndex(const SparseMap& map, int frame,
                             const std::optional<LabelSet>& class_filter,
                             const MatcherOptions& options, const LabelSet& exclude_classes) {
  const MapFrame& f = map.frames[frame];
  for (int k = 0; k < static_cast<int>(f.size()); ++k)
    if (passes(map, f.landmark[k], class_filter, exclude_classes)) keypoints_.push_back(k);
  if (keypoints_.empty()) return;
  cv::Mat d(static_cast<int>(keypoints_.size()), f.descriptors.cols, f.descriptors.type());
  for (size_t i = 0; i < keypoints_.size(); ++i)
    f.descriptors.row(keypoints_[i]).copyTo(d.row(static_cast<int>(i)));
  matcher_ = std::make_unique<FrameMatcher>(d, descriptorNorm(map), options);
}

std::vector<cv::DMatch> LandmarkIndex::match(const cv::Mat& query,
                                             const FrameMatcher* reverse) const {
  if (!matcher_ || query.rows == 0) return {};
  std::vector<cv::DMatch> out = matcher_->match(query, {}, reverse);
  for (cv::DMatch& m : out) m.trainIdx = keypoints_[m.trainIdx];
  return out;
}

std::vector<LandmarkIndex> buildLandmarkIndexes(const SparseMap& map,
                                                const std::optional<LabelSet>& class_filter,
                                                const MatcherOptions& options,
                                                const LabelSet& exclude_classes,
                                                const FrameIndexed& indexed) {
  std::vector<LandmarkIndex> out;
  out.reserve(map.frames.size());
  for (int f = 0; f < static_cast<int>(map.frames.size()); ++f) {
    out.emplace_back(map, f, class_filter, options, exclude_classes);
    if (indexed) indexed(f);
  }
  return out;
}

ClassLandmarkIndexes classLandmarkIndexes(const SparseMap& map, int frame, const LabelSet& classes,
                                          const MatcherOptions& options) {
  ClassLandmarkIndexes out;
  LabelSet present;
  for (const int l : map.frames[frame].landmark)
    if (l >= 0 && map.landmarks[l].class_id >= 0) present.set(map.landmarks[l].class_id);
  for (const int c : (present & classes).ids()) {
    out.class_ids.push_back(c);
    out.indexes.emplace_back(map, frame, LabelSet::of(c), options);
  }
  return out;
}

std::vector<ClassLandmarkIndexes> buildClassLandmarkIndexes(const SparseMap& map,
                                                            const LabelSet& classes,
                                                            const MatcherOptions& options,
                                                            const FrameIndexed& indexed) {
  std::vector<ClassLandmarkIndexes> out;
  out.reserve(map.frames.size());
  for (int f = 0; f < static_cast<int>(map.frames.size()); ++f) {
    out.push_back(classLandmarkIndexes(map, f, classes, options));
    if (indexed) indexed(f);
  }
  return out;
}

}  // namespace semloc
