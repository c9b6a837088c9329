#include "semloc/detection/detector.h"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "semloc/detection/nms.h"
#include "semloc/util/error.h"

namespace semloc {

namespace fs = std::filesystem;

void DetectorOptions::Check() const {
  require(!model.empty(), "detector: a model file is needed (--model)");
  require(!score || (*score >= 0 && *score <= 1), "detector: --score must be in [0, 1]");
  require(nms >= 0 && nms <= 1, "detector: --nms must be in [0, 1]");
  require(threads >= 1 && threads <= 256, "detector: --threads must be in [1, 256]");
}

struct Detector::Net {
  cv::dnn::Net net;
};

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;

ModelCard resolveModelCard(const DetectorOptions& options) {
  const fs::path model = resolveModelPath(options.model);
  ModelCard card = loadModelCard(findModelCard(model, options.card));
  if (options.classes) {
    const ClassSet classes = loadClassSet(*options.classes);
    if (classes.size() != card.classes.size())
      throw InputError(options.classes->string() + ": " + std::to_string(classes.size()) +
                       " classes, the model card " + card.source.string() + " has " +
                       std::to_string(card.classes.size()));
    ModelCard with = card;
    with.classes = classes;
    with.Check();
    return with;
  }
  return card;
}

PreparedInput prepareInput(const cv::Mat& image, const InputSpec& spec) {
  cv::Mat bgr;
  if (image.channels() == 1)
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4)
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  else
    bgr = image;
  PreparedInput p;
  p.transform.image = image.size();
  const cv::Size net(spec.width, spec.height);
  double sx = double(net.width) / image.cols, sy = double(net.height) / image.rows;
  cv::Size inner = net;
  if (spec.letterbox) {
    sx = sy = std::min(sx, sy);
    inner = {std::max(1, static_cast<int>(std::lround(image.cols * sx))),
             std::max(1, static_cast<int>(std::lround(image.rows * sy)))};
  }
  const bool shrink = inner.width < image.cols || inner.height < image.rows;
  cv::Mat resized;
  cv::resize(bgr, resized, inner, 0, 0,
             spec.area_interpolation && shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat canvas = resized;
  if (spec.letterbox) {
    const int left = (net.width - inner.width) / 2, top = (net.height - inner.height) / 2;
    cv::copyMakeBorder(resized, canvas, top, net.height - inner.height - top, left,
                       net.width - inner.width - left, cv::BORDER_CONSTANT,
                       cv::Scalar::all(spec.pad_value));
    p.transform.offset_x = left;
    p.transform.offset_y = top;
  }
  p.transform.scale_x = double(inner.width) / image.cols;
  p.transform.scale_y = double(inner.height) / image.rows;
  p.blob = cv::dnn::blobFromImage(canvas, spec.scale, net, cv::Scalar::all(spec.mean), spec.rgb,
                                  false, CV_32F);
  return p;
}

Detector::Detector(const DetectorOptions& options) : options_(options) {
  options_.Check();
  card_ = resolveModelCard(options_);
  options_.model = resolveModelPath(options_.model);
  net_ = std::make_unique<Net>();
  const std::string src = options_.model.string();
  try {
    net_->net = cv::dnn::readNetFromONNX(src);
  } catch (const cv::Exception& e) {
    throw InputError(src + ": cannot load the ONNX model (corrupt or unsupported): " + e.err);
  }
  if (net_->net.empty()) throw InputError(src + ": cannot load the ONNX model (empty network)");
  net_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // One blank forward pass: the model must accept the card's input and give its output.
  const cv::Mat blank(card_.input.height, card_.input.width, CV_8UC3, cv::Scalar::all(0));
  cv::Mat out;
  try {
    out = forward(prepareInput(blank, card_.input).blob);
  } catch (const cv::Exception& e) {
    throw InputError(src + ": the model does not run on the input of its card " +
                     card_.source.string() + " (" + std::to_string(card_.input.width) + "x" +
                     std::to_string(card_.input.height) + "): " + e.err);
  }
  try {
    decodeOutput(out, card_, PreparedInput{}.transform, 2.0f);
  } catch (const InputError& e) {
    throw InputError(src + ": " + e.what());
  }
  if (!card_.output_shape.empty()) {
    std::vector<int> shape(out.size.p, out.size.p + out.dims);
    if (shape != card_.output_shape)
      throw InputError(src + ": the model's output shape contradicts its card " +
                       card_.source.string());
  }
}

cv::Mat Detector::forward(const cv::Mat& blob) {
  net_->net.setInput(blob);
  return net_->net.forward().clone();
}

std::vector<Detection> Detector::detect(const cv::Mat& image) {
  const PreparedInput in = prepareInput(image, card_.input);
  cv::Mat out;
  try {
    out = forward(in.blob);
  } catch (const cv::Exception& e) {
    throw InputError(options_.model.string() + ": inference failed: " + e.err);
  }
  return nonMaximumSuppression(decodeOutput(out, card_, in.transform, minScore()), options_.nms,
                               options_.class_agnostic);
}

}  // namespace semloc
