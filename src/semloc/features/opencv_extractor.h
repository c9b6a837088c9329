#pragma once

#include "semloc/features/extractor.h"

namespace semloc {

// OpenCV's SIFT, ORB and AKAZE behind the FeatureExtractor interface.
class OpenCvExtractor : public FeatureExtractor {
 public:
  explicit OpenCvExtractor(const ExtractorOptions& options);
  Features extract(const cv::Mat& gray, const cv::Mat& mask) const override;
  const ExtractorOptions& options() const override { return options_; }

 private:
  ExtractorOptions options_;
};

}  // namespace semloc
