#pragma once

#include <memory>
#include <opencv2/features2d.hpp>
#include <string>
#include <vector>

#include "semloc/features/extractor.h"
#include "semloc/features/xfeat/xfeat_decode.h"
#include "semloc/features/xfeat/xfeat_model.h"

namespace semloc::xfeat {

struct XFeatOptions {
  std::string model;  // the ONNX file; "" = findModel(kModelFileName)
  DecodeOptions decode;
  // false (default): the network sees the whole image and the mask selects keypoints after it
  // (the network's cost does not shrink with the mask). true: the paper's pre-processing, the
  // network runs on the masked image (zero outside the mask) and keypoints stay inside the mask.
  bool masked_input = false;
  int threads = 0;  // > 0: OpenCV workers per forward pass (XFeatModel::run); 0 = OpenCV's own

  void Check() const;  // throws OptionError
};

// Milliseconds of the stages of one detectAndCompute.
struct XFeatTimes {
  double network = 0, keypoints = 0, descriptors = 0;
};

// The image fitted into the network's 640x480 input: scaled by `scale` (keeping its aspect),
// padded with zeros at the right and bottom; `valid` (CV_8U, network pixels) marks the pixels
// that map into the image (and into the mask, when given).
struct NetworkFrame {
  double scale = 1;
  cv::Mat input, valid;
};
NetworkFrame fitToNetwork(const cv::Mat& gray, const cv::Mat& mask, bool masked_input);

// XFeat local features as a cv::Feature2D: keypoints in the image's own pixels (angle -1: no
// orientation; size: one network cell in image pixels; response: heat x reliability), 64-D
// unit-length CV_32F descriptors matched with NORM_L2. Stateless after construction and
// thread-safe (the model is shared, XFeatModel::load).
class XFeatFeature2D : public cv::Feature2D {
 public:
  // Loads the model (throws InputError naming the path and the expected shape).
  explicit XFeatFeature2D(const XFeatOptions& options = XFeatOptions());
  static cv::Ptr<XFeatFeature2D> create(const XFeatOptions& options = XFeatOptions());

  void detectAndCompute(cv::InputArray image, cv::InputArray mask,
                        std::vector<cv::KeyPoint>& keypoints, cv::OutputArray descriptors,
                        bool useProvidedKeypoints = false) override;
  int descriptorSize() const override { return kDescriptorSize; }
  int descriptorType() const override { return CV_32F; }
  int defaultNorm() const override { return cv::NORM_L2; }
  cv::String getDefaultName() const override { return "Feature2D.SEMLOC_XFEAT"; }

  // The const core of detectAndCompute. gray: CV_8UC1; mask: empty or CV_8UC1 of its size.
  // use_provided: describe `keypoints` as given (no detection).
  void run(const cv::Mat& gray, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints,
           cv::Mat* descriptors, bool use_provided, XFeatTimes* times = nullptr) const;
  // run(gray, masks[i], ...) for every mask (no provided keypoints): without masked_input the
  // network's input does not depend on the mask, so it runs once and each mask selects its
  // keypoints from the same output. The same keypoints and descriptors as run() mask by mask.
  void runEach(const cv::Mat& gray, const std::vector<cv::Mat>& masks,
               std::vector<std::vector<cv::KeyPoint>>& keypoints,
               std::vector<cv::Mat>& descriptors) const;

  const XFeatOptions& options() const { return options_; }
  const XFeatModel& model() const { return *model_; }

 private:
  // Keypoints (detected in `frame.valid`, or `keypoints` as given) and their descriptors from
  // one forward pass's output.
  void decode(const NetworkOutput& out, const NetworkFrame& frame,
              std::vector<cv::KeyPoint>& keypoints, cv::Mat* descriptors, bool use_provided,
              double* ms_keypoints, double* ms_descriptors) const;

  XFeatOptions options_;
  std::shared_ptr<const XFeatModel> model_;
};

}  // namespace semloc::xfeat

namespace semloc {

// XFeat behind the FeatureExtractor interface ("xfeat"). From ExtractorOptions: max_features
// (top-k; 0 = 4096), threshold (heat-map peak threshold; < 0 = 0.005), model (path; "" = the
// model search, findModel), masked_input (the paper's pre-processing).
class XFeatExtractor : public FeatureExtractor {
 public:
  explicit XFeatExtractor(const ExtractorOptions& options, int threads = 0);
  Features extract(const cv::Mat& gray, const cv::Mat& mask = cv::Mat()) const override;
  // One forward pass for every mask (without masked_input; with it, one pass per mask).
  std::vector<Features> extractEach(const cv::Mat& gray,
                                    const std::vector<cv::Mat>& masks) const override;
  const ExtractorOptions& options() const override { return options_; }
  const xfeat::XFeatFeature2D& xfeat() const { return *xfeat_; }

  static xfeat::XFeatOptions xfeatOptions(const ExtractorOptions& options, int threads = 0);
  static constexpr int kDefaultTopK = 4096;
  static constexpr int kDefaultTopKPerPass = 1024;  // masked_input: per network pass

 private:
  ExtractorOptions options_;
  cv::Ptr<xfeat::XFeatFeature2D> xfeat_;
};

}  // namespace semloc
