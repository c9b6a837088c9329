#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

namespace semloc::xfeat {

// The network's fixed geometry (the ONNX export takes only this size).
inline constexpr int kInputWidth = 640, kInputHeight = 480;
inline constexpr int kCell = 8;  // one output cell per 8x8 input pixels
inline constexpr int kGridWidth = kInputWidth / kCell, kGridHeight = kInputHeight / kCell;
inline constexpr int kDescriptorSize = 64;
// The model file's name where semloc looks for it (findModel).
inline constexpr const char* kModelFileName = "xfeat_640x480.onnx";

// What the model is expected to be, for error messages.
std::string expectedModelShape();

// The three outputs of one forward pass, each CV_32F with one row per channel and one column per
// cell (row-major over the 60x80 grid): dense descriptors (64 rows, not yet normalised), keypoint
// logits (65 rows: 64 positions in the cell, row-major, then the dustbin) and reliability (1 row).
struct NetworkOutput {
  cv::Mat descriptors, logits, reliability;
};

// XFeat (Potje et al., CVPR 2024) as an ONNX network run by OpenCV's dnn module. Loading reads
// the file once, checks it (one forward pass on a blank image: three outputs of the expected
// shapes) and keeps the bytes; forward passes may run from many threads at once (each takes a
// network of a small pool, created from the bytes on demand).
class XFeatModel {
 public:
  // The model at `path`, loaded once per process (cached by path, size and modification time).
  // Throws InputError naming the path and the expected shape when the file is missing, is not a
  // readable ONNX network, or does not take [1,3,480,640] and give the three outputs.
  static std::shared_ptr<const XFeatModel> load(const std::filesystem::path& path);

  explicit XFeatModel(const std::filesystem::path& path);
  ~XFeatModel();
  XFeatModel(const XFeatModel&) = delete;
  XFeatModel& operator=(const XFeatModel&) = delete;

  // One forward pass on a 640x480 CV_8UC1 image (fed as RGB in [0, 1], all channels equal).
  // threads > 0: OpenCV's workers for this pass are limited to that many (TBB global_control);
  // 0: OpenCV's own setting. The outputs do not depend on it.
  NetworkOutput run(const cv::Mat& gray640x480, int threads = 0) const;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::unique_ptr<cv::dnn::Net> makeNet() const;
  NetworkOutput forward(cv::dnn::Net& net, const cv::Mat& gray) const;

  std::filesystem::path path_;
  std::vector<char> bytes_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<cv::dnn::Net>> free_;  // guarded by mutex_
};

}  // namespace semloc::xfeat
