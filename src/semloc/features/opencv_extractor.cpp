#include "semloc/features/opencv_extractor.h"

#include <opencv2/features2d.hpp>

#include "semloc/util/error.h"

namespace semloc {

OpenCvExtractor::OpenCvExtractor(const ExtractorOptions& options) : options_(options) {
  options_.Check();
  require(options_.name == "sift" || options_.name == "orb" || options_.name == "akaze",
          "OpenCvExtractor: unsupported extractor '" + options_.name + "'");
}

Features OpenCvExtractor::extract(const cv::Mat& gray, const cv::Mat& mask) const {
  require(!gray.empty() && gray.type() == CV_8UC1, "extract: expects an 8-bit grayscale image");
  require(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == gray.size()),
          "extract: mask must be 8-bit and of the image's size");
  // A new OpenCV object per call keeps extract() const and thread-safe; construction is cheap.
  cv::Ptr<cv::Feature2D> f;
  Features out;
  if (options_.name == "sift") {
    const double contrast = options_.threshold >= 0 ? options_.threshold : 0.04;
    f = cv::SIFT::create(options_.max_features, 3, contrast);
    out.norm = cv::NORM_L2;
  } else if (options_.name == "orb") {
    const int n = options_.max_features > 0 ? options_.max_features : 5000;
    const int fast = options_.threshold >= 0 ? static_cast<int>(options_.threshold) : 20;
    f = cv::ORB::create(n, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, fast);
    out.norm = cv::NORM_HAMMING;
  } else {
    const float thr = options_.threshold >= 0 ? static_cast<float>(options_.threshold) : 0.001f;
    f = cv::AKAZE::create(
        options_.upright ? cv::AKAZE::DESCRIPTOR_MLDB_UPRIGHT : cv::AKAZE::DESCRIPTOR_MLDB, 0, 3,
        thr);
    out.norm = cv::NORM_HAMMING;
  }
  f->detectAndCompute(gray, mask, out.keypoints, out.descriptors);
  if (options_.upright && options_.name != "akaze") {
    // SIFT and ORB have no upright switch: describe again with the angle fixed.
    for (auto& kp : out.keypoints) kp.angle = 0.f;
    f->compute(gray, out.keypoints, out.descriptors);
  }
  return out;
}

}  // namespace semloc
