#include "semloc/localization/query_features.h"

namespace semloc {

cv::Mat queryMask(ModeStrategy::Mask rule, const std::vector<Detection>& detections, cv::Size size,
                  const ClassMasks& classes) {
  switch (rule) {
    case ModeStrategy::Mask::kWholeImage:
      return {};
    case ModeStrategy::Mask::kStaticBoxes:
      return maskFromDetections(detections, size, classes.statik);
    case ModeStrategy::Mask::kOutsideMovable:
      return ~maskFromDetections(detections, size, classes.movable);
  }
  return {};
}

void splitMatchSets(ModeStrategy::Primary rule, const ClassMasks& classes, QueryFeatures& q) {
  q.primary.clear();
  q.additions.clear();
  for (int i = 0; i < static_cast<int>(q.labels.size()); ++i) {
    const LabelSet& l = q.labels[i];
    switch (rule) {
      case ModeStrategy::Primary::kAll:
        q.primary.push_back(i);
        break;
      case ModeStrategy::Primary::kNotMovable:
        if (!(l & classes.movable)) q.primary.push_back(i);
        break;
      case ModeStrategy::Primary::kStaticLabelled:
        if (l & classes.statik)
          q.primary.push_back(i);
        else if (l.empty())
          q.additions.push_back(i);
        break;
      case ModeStrategy::Primary::kStaticFirst:
        (l & classes.statik ? q.primary : q.additions).push_back(i);
        break;
    }
  }
}

std::vector<float> retrievalWeights(const QueryFeatures& query, const ModeStrategy& mode,
                                    const ClassMasks& classes, double movable_weight) {
  if (!mode.retrieve_weighted) return {};
  std::vector<float> w(query.labels.size(), 1.0f);
  bool any_movable = false, any_weight = false;
  for (size_t i = 0; i < w.size(); ++i) {
    if (query.labels[i].intersects(classes.movable)) {
      w[i] = static_cast<float>(movable_weight);
      any_movable = true;
    }
    any_weight = any_weight || w[i] > 0;
  }
  return any_movable && any_weight ? w : std::vector<float>{};
}

QueryFeatures extractQueryFeatures(const cv::Mat& gray, const std::vector<Detection>& detections,
                                   const FeatureExtractor& extractor, const ModeStrategy& mode,
                                   const ClassMasks& classes) {
  QueryFeatures q;
  const cv::Mat mask = queryMask(mode.mask, detections, gray.size(), classes);
  if (mask.empty() || cv::countNonZero(mask) > 0) q.features = extractor.extract(gray, mask);
  q.labels = labelKeypoints(q.features.keypoints, detections);
  splitMatchSets(mode.primary, classes, q);
  return q;
}

}  // namespace semloc
