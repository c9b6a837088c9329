#include "semloc/features/surf/surf_extractor.h"

#include "semloc/util/error.h"

namespace semloc {

surf::SurfOptions SurfExtractor::surfOptions(const ExtractorOptions& options) {
  surf::SurfOptions s;
  if (options.threshold >= 0) s.hessian_threshold = options.threshold;
  s.upright = options.upright;
  s.extended = options.extended;
  s.max_keypoints = options.max_features;
  if (options.dynamic()) {
    s.mode = surf::ThresholdMode::kOnePass;
    s.dynamic.min_features = options.dynamic_min;
    s.dynamic.max_features = options.dynamic_max;
  }
  return s;
}

SurfExtractor::SurfExtractor(const ExtractorOptions& options)
    : SurfExtractor(options, surfOptions(options)) {}

SurfExtractor::SurfExtractor(const ExtractorOptions& options, const surf::SurfOptions& surf_options)
    : options_(options) {
  options_.Check();
  surf_ = surf::SurfFeature2D::create(surf_options);
}

Features SurfExtractor::extract(const cv::Mat& gray, const cv::Mat& mask) const {
  Features out;
  out.norm = cv::NORM_L2;
  if (surf_->options().mode == surf::ThresholdMode::kSequential) {
    surf_->detectAndCompute(gray, mask, out.keypoints, out.descriptors);  // serialised inside
  } else {
    surf_->run(gray, mask, out.keypoints, &out.descriptors, false);
  }
  return out;
}

}  // namespace semloc
