#pragma once

#include "semloc/features/extractor.h"
#include "semloc/features/surf/surf.h"

namespace semloc {

// semloc's SURF behind the FeatureExtractor interface ("surf"). From ExtractorOptions:
// threshold (< 0 = 400), upright, extended, dynamic_min/max (set = one-pass dynamic threshold
// with those bounds), max_features (> 0 = keep the N strongest).
//
// Stateless (and usable from many threads at once) in the fixed and one-pass modes. Built from
// SurfOptions with ThresholdMode::kSequential, it carries the threshold from one extract() call
// to the next (the Astrobee behaviour): calls are serialised and depend on the frame order.
class SurfExtractor : public FeatureExtractor {
 public:
  explicit SurfExtractor(const ExtractorOptions& options);
  SurfExtractor(const ExtractorOptions& options, const surf::SurfOptions& surf_options);

  Features extract(const cv::Mat& gray, const cv::Mat& mask = cv::Mat()) const override;
  const ExtractorOptions& options() const override { return options_; }
  const surf::SurfFeature2D& surf() const { return *surf_; }

  // The SURF settings that ExtractorOptions stand for.
  static surf::SurfOptions surfOptions(const ExtractorOptions& options);

 private:
  ExtractorOptions options_;
  cv::Ptr<surf::SurfFeature2D> surf_;
};

}  // namespace semloc
