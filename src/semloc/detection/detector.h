#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "semloc/detection/decoders.h"
#include "semloc/detection/model_card.h"
#include "semloc/semantic/detections.h"

namespace semloc {

struct DetectorOptions {
  std::filesystem::path model;                // the ONNX file (resolveModelPath)
  std::optional<std::filesystem::path> card;  // default: findModelCard
  // Replaces the card's class names / static flags (same count, ids 0..C-1 in output order).
  std::optional<std::filesystem::path> classes;
  std::optional<float> score;   // minimum score of a kept box (default: the card's, else 0.5)
  double nms = 0.45;            // NMS IoU threshold
  bool class_agnostic = false;  // NMS over all classes (default: per class)
  int threads = 1;              // detectImages: images in parallel, one network per worker

  void Check() const;
};

// A network input and how it maps back to the image.
struct PreparedInput {
  cv::Mat blob;  // 1 x 3 x H x W float32
  InputTransform transform;
};

// The card's pre-processing of an 8-bit image (gray or BGR): resize (stretch or letterbox),
// colour order, (v - mean) * scale, HWC -> CHW.
PreparedInput prepareInput(const cv::Mat& image, const InputSpec& spec);

// One loaded network. Loading reads the card, the ONNX file and runs one forward pass on a blank
// input to check that the model's output agrees with the card; any failure is one InputError
// naming the file. detect() is not thread-safe (OpenCV's Net is stateful): one per thread.
class Detector {
 public:
  explicit Detector(const DetectorOptions& options);
  ~Detector();
  Detector(Detector&&) noexcept;

  const ModelCard& card() const { return card_; }
  const DetectorOptions& options() const { return options_; }
  // The minimum score of a kept box: the options', else the card's.
  float minScore() const { return options_.score.value_or(card_.score); }
  // Boxes of an 8-bit image (gray or BGR) in its own pixels, after NMS, by descending score.
  std::vector<Detection> detect(const cv::Mat& image);
  // The raw network output of a prepared input.
  cv::Mat forward(const cv::Mat& blob);

 private:
  struct Net;
  DetectorOptions options_;
  ModelCard card_;
  std::unique_ptr<Net> net_;
};

// The card a DetectorOptions resolves to (card file, --classes override), checked.
ModelCard resolveModelCard(const DetectorOptions& options);

}  // namespace semloc
