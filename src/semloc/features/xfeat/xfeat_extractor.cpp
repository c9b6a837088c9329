#include "semloc/features/xfeat/xfeat_extractor.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "semloc/features/model_path.h"
#include "semloc/util/error.h"
#include "semloc/util/stopwatch.h"

namespace semloc::xfeat {

void XFeatOptions::Check() const {
  decode.Check();
  require(threads >= 0, "xfeat: threads must be >= 0");
}

NetworkFrame fitToNetwork(const cv::Mat& gray, const cv::Mat& mask, bool masked_input) {
  NetworkFrame f;
  f.scale = std::min(static_cast<double>(kInputWidth) / gray.cols,
                     static_cast<double>(kInputHeight) / gray.rows);
  const int w = std::min(kInputWidth, static_cast<int>(std::lround(gray.cols * f.scale)));
  const int h = std::min(kInputHeight, static_cast<int>(std::lround(gray.rows * f.scale)));
  cv::Mat source = gray;
  if (masked_input && !mask.empty()) {
    source = cv::Mat(gray.size(), CV_8UC1, cv::Scalar(0));
    gray.copyTo(source, mask);
  }
  f.input = cv::Mat(kInputHeight, kInputWidth, CV_8UC1, cv::Scalar(0));
  cv::resize(source, f.input(cv::Rect(0, 0, w, h)), {w, h}, 0, 0,
             f.scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  // A network pixel is valid when it maps (x / scale, rounded) into the image and the mask.
  f.valid = cv::Mat(kInputHeight, kInputWidth, CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    const int iy = std::min(gray.rows - 1, static_cast<int>(std::lround(y / f.scale)));
    const uchar* m = mask.empty() ? nullptr : mask.ptr<uchar>(iy);
    uchar* v = f.valid.ptr<uchar>(y);
    for (int x = 0; x < w; ++x) {
      const int ix = std::min(gray.cols - 1, static_cast<int>(std::lround(x / f.scale)));
      v[x] = !m || m[ix] ? 255 : 0;
    }
  }
  return f;
}

XFeatFeature2D::XFeatFeature2D(const XFeatOptions& options) : options_(options) {
  options_.Check();
  model_ = XFeatModel::load(findModel(kModelFileName, options_.model, "--model"));
}

cv::Ptr<XFeatFeature2D> XFeatFeature2D::create(const XFeatOptions& options) {
  return cv::makePtr<XFeatFeature2D>(options);
}

void XFeatFeature2D::detectAndCompute(cv::InputArray image, cv::InputArray mask,
                                      std::vector<cv::KeyPoint>& keypoints,
                                      cv::OutputArray descriptors, bool useProvidedKeypoints) {
  cv::Mat gray = image.getMat();
  if (gray.channels() == 3) cv::cvtColor(gray, gray, cv::COLOR_BGR2GRAY);
  cv::Mat desc;
  run(gray, mask.getMat(), keypoints, descriptors.needed() ? &desc : nullptr, useProvidedKeypoints);
  if (descriptors.needed()) desc.copyTo(descriptors);
}

namespace {

void checkInput(const cv::Mat& gray, const cv::Mat& mask) {
  require(!gray.empty() && gray.type() == CV_8UC1, "xfeat: expects an 8-bit grayscale image");
  require(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == gray.size()),
          "xfeat: mask must be 8-bit and of the image's size");
}

}  // namespace

void XFeatFeature2D::decode(const NetworkOutput& out, const NetworkFrame& frame,
                            std::vector<cv::KeyPoint>& keypoints, cv::Mat* descriptors,
                            bool use_provided, double* ms_keypoints, double* ms_descriptors) const {
  Stopwatch timer;
  std::vector<cv::Point2f> pixels;
  if (use_provided) {
    for (const auto& kp : keypoints)
      pixels.emplace_back(static_cast<float>(kp.pt.x * frame.scale),
                          static_cast<float>(kp.pt.y * frame.scale));
  } else {
    const auto found = detectKeypoints(out, frame.valid, options_.decode);
    keypoints.clear();
    const float size = static_cast<float>(kCell / frame.scale);
    for (const auto& k : found) {
      pixels.push_back(k.pt);
      keypoints.emplace_back(static_cast<float>(k.pt.x / frame.scale),
                             static_cast<float>(k.pt.y / frame.scale), size, -1.f, k.score, 0, -1);
    }
  }
  if (ms_keypoints) *ms_keypoints = timer.lapMs();
  if (descriptors) *descriptors = sampleDescriptors(out, pixels);
  if (ms_descriptors) *ms_descriptors = timer.lapMs();
}

void XFeatFeature2D::run(const cv::Mat& gray, const cv::Mat& mask,
                         std::vector<cv::KeyPoint>& keypoints, cv::Mat* descriptors,
                         bool use_provided, XFeatTimes* times) const {
  checkInput(gray, mask);
  Stopwatch timer;
  const NetworkFrame frame = fitToNetwork(gray, mask, options_.masked_input);
  const NetworkOutput out = model_->run(frame.input, options_.threads);
  XFeatTimes t;
  t.network = timer.lapMs();
  decode(out, frame, keypoints, descriptors, use_provided, &t.keypoints, &t.descriptors);
  if (times) *times = t;
}

void XFeatFeature2D::runEach(const cv::Mat& gray, const std::vector<cv::Mat>& masks,
                             std::vector<std::vector<cv::KeyPoint>>& keypoints,
                             std::vector<cv::Mat>& descriptors) const {
  keypoints.assign(masks.size(), {});
  descriptors.assign(masks.size(), cv::Mat());
  for (const auto& mask : masks) checkInput(gray, mask);
  std::optional<NetworkOutput> shared;  // without masked_input: one pass for every mask
  for (size_t i = 0; i < masks.size(); ++i) {
    const NetworkFrame frame = fitToNetwork(gray, masks[i], options_.masked_input);
    std::optional<NetworkOutput> own;  // masked_input: the network sees this mask's image
    if (options_.masked_input)
      own = model_->run(frame.input, options_.threads);
    else if (!shared)
      shared = model_->run(frame.input, options_.threads);
    decode(own ? *own : *shared, frame, keypoints[i], &descriptors[i], false, nullptr, nullptr);
  }
}

}  // namespace semloc::xfeat

namespace semloc {

xfeat::XFeatOptions XFeatExtractor::xfeatOptions(const ExtractorOptions& options, int threads) {
  xfeat::XFeatOptions x;
  x.model = options.model;
  x.decode.top_k = options.max_features > 0 ? options.max_features
                   : options.masked_input   ? kDefaultTopKPerPass
                                            : kDefaultTopK;
  if (options.threshold >= 0) x.decode.threshold = static_cast<float>(options.threshold);
  x.masked_input = options.masked_input;
  x.threads = threads;
  return x;
}

XFeatExtractor::XFeatExtractor(const ExtractorOptions& options, int threads) : options_(options) {
  options_.Check();
  require(options_.name == "xfeat",
          "XFeatExtractor: unsupported extractor '" + options_.name + "'");
  xfeat_ = xfeat::XFeatFeature2D::create(xfeatOptions(options_, threads));
}

Features XFeatExtractor::extract(const cv::Mat& gray, const cv::Mat& mask) const {
  Features out;
  out.norm = cv::NORM_L2;
  xfeat_->run(gray, mask, out.keypoints, &out.descriptors, false);
  return out;
}

std::vector<Features> XFeatExtractor::extractEach(const cv::Mat& gray,
                                                  const std::vector<cv::Mat>& masks) const {
  std::vector<std::vector<cv::KeyPoint>> keypoints;
  std::vector<cv::Mat> descriptors;
  xfeat_->runEach(gray, masks, keypoints, descriptors);
  std::vector<Features> out(masks.size());
  for (size_t i = 0; i < masks.size(); ++i) {
    out[i].norm = cv::NORM_L2;
    out[i].keypoints = std::move(keypoints[i]);
    out[i].descriptors = descriptors[i];
  }
  return out;
}

}  // namespace semloc
