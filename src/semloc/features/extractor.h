#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace semloc {

// What an extractor returns: keypoints (OpenCV convention), one descriptor row per keypoint,
// and the norm to match them with (cv::NORM_L2 for float, cv::NORM_HAMMING for binary).
struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  int norm = cv::NORM_L2;

  size_t size() const { return keypoints.size(); }
  bool binary() const { return norm == cv::NORM_HAMMING || norm == cv::NORM_HAMMING2; }
};

// Settings of a feature extractor. Every field has a default; `name` selects the algorithm.
struct ExtractorOptions {
  std::string name = "sift";  // sift | orb | akaze | surf | xfeat
  int max_features = 0;       // keep the N best (0 = all for sift, 5000 for orb, 4096 for xfeat)
  double threshold = -1;      // algorithm's own detector threshold; < 0 = its default
  bool upright = false;       // no orientation (where the algorithm supports it)
  bool extended = false;      // 128-D descriptor (surf)
  // The dynamic detector threshold (surf only): keep the feature count in [dynamic_min,
  // dynamic_max]. Both 0 = off (the fixed threshold); otherwise 0 < dynamic_min <= dynamic_max.
  int dynamic_min = 0;
  int dynamic_max = 0;
  // xfeat (learned, XFeat): the ONNX model file ("" = the model search, features/model_path.h;
  // a run-time location, not saved by toJson) and the paper's pre-processing (masked_input: the
  // network runs on the masked image; false = the mask selects keypoints after the network).
  std::string model = "";
  bool masked_input = false;

  // The paper's (Astrobee's) extractor: surf with the dynamic threshold at its default bounds
  // (surf::DynamicThresholdOptions: 1000..5000 features). The default of the maps of
  // `semloc map build` and `semloc demo`.
  static ExtractorOptions surfDynamic();
  // XFeat with top-k `top_k` (learned features; matched by mutual nearest neighbour,
  // MatcherOptions::mutualNearest).
  static ExtractorOptions xfeat(int top_k = 0, const std::string& model = "");
  bool learned() const { return name == "xfeat"; }

  bool dynamic() const { return dynamic_min != 0 || dynamic_max != 0; }
  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
  static ExtractorOptions fromJson(const nlohmann::json& j);
};

// The dynamic threshold's bounds as text: "off", or "MIN:MAX".
std::string dynamicRangeText(int min, int max);
// Parses "off" (both 0) or "MIN:MAX" (integers, 0 < MIN <= MAX); throws OptionError naming the
// text. The one rule of ExtractorOptions::Check for the two bounds.
void parseDynamicRange(const std::string& text, int& min, int& max);

// A feature extractor. Implementations are stateless after construction unless documented, so
// one instance serves many threads.
class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;
  // Detects keypoints inside `mask` (CV_8U, non-zero = allowed; empty = whole image) of an
  // 8-bit grayscale image, and describes them.
  virtual Features extract(const cv::Mat& gray, const cv::Mat& mask = cv::Mat()) const = 0;
  // extract(gray, masks[i]) for every mask, in their order (an empty mask: the whole image).
  // An extractor whose work before the mask is applied does not depend on it (a learned one
  // that selects keypoints after its network) does that work once for all of them.
  virtual std::vector<Features> extractEach(const cv::Mat& gray,
                                            const std::vector<cv::Mat>& masks) const;
  virtual const ExtractorOptions& options() const = 0;
};

// Creates the extractor named by options.name; throws OptionError for an unknown name.
std::unique_ptr<FeatureExtractor> createExtractor(const ExtractorOptions& options);
// Names accepted by createExtractor.
std::vector<std::string> extractorNames();

}  // namespace semloc
