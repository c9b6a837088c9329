#include "semloc/features/xfeat/xfeat_model.h"

#include <tbb/global_control.h>

#include <map>
#include <opencv2/core/utils/logger.hpp>
#include <optional>
#include <tuple>

#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"

namespace semloc::xfeat {

namespace fs = std::filesystem;

std::string expectedModelShape() {
  return "expected an XFeat ONNX network with input float32 [1,3,480,640] (RGB in [0,1]) and "
         "outputs [1,64,60,80], [1,65,60,80], [1,1,60,80]";
}

namespace {

InputError modelError(const fs::path& path, const std::string& problem) {
  return InputError(path.string() + ": " + problem + " (" + expectedModelShape() + ")");
}

// An output [1, C, 60, 80] as C rows of 4800 cells (a copy).
cv::Mat channelsByCells(const cv::Mat& blob) {
  return cv::Mat(blob.size[1], kGridWidth * kGridHeight, CV_32F,
                 const_cast<float*>(blob.ptr<float>()))
      .clone();
}

bool isGrid(const cv::Mat& blob, int channels) {
  return blob.type() == CV_32F && blob.dims == 4 && blob.size[0] == 1 && blob.size[1] == channels &&
         blob.size[2] == kGridHeight && blob.size[3] == kGridWidth;
}

// The output of each role (descriptors 64, logits 65, reliability 1 channel), or nothing.
std::optional<NetworkOutput> assignOutputs(const std::vector<cv::Mat>& outs) {
  NetworkOutput o;
  for (const auto& b : outs) {
    if (isGrid(b, kDescriptorSize) && o.descriptors.empty())
      o.descriptors = channelsByCells(b);
    else if (isGrid(b, kCell * kCell + 1) && o.logits.empty())
      o.logits = channelsByCells(b);
    else if (isGrid(b, 1) && o.reliability.empty())
      o.reliability = channelsByCells(b);
  }
  if (o.descriptors.empty() || o.logits.empty() || o.reliability.empty()) return std::nullopt;
  return o;
}

std::string shapesText(const std::vector<cv::Mat>& outs) {
  std::string s;
  for (const auto& b : outs) {
    std::string one;
    for (int d = 0; d < b.dims; ++d) one += (d ? "," : "") + std::to_string(b.size[d]);
    s += (s.empty() ? "[" : ", [") + one + "]";
  }
  return s.empty() ? "none" : s;
}

// Silences OpenCV's own log while a model is checked: a bad model gives one message, ours.
class QuietOpenCv {
 public:
  QuietOpenCv() : saved_(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCv() { cv::utils::logging::setLogLevel(saved_); }

 private:
  cv::utils::logging::LogLevel saved_;
};

}  // namespace

XFeatModel::XFeatModel(const fs::path& path) : path_(path) {
  const QuietOpenCv quiet;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw modelError(path, "model file not found");
  const std::string content = readFile(path);
  bytes_.assign(content.begin(), content.end());
  if (bytes_.empty()) throw modelError(path, "model file is empty");
  std::unique_ptr<cv::dnn::Net> net;
  try {
    net = makeNet();
  } catch (const cv::Exception& e) {
    throw modelError(path, "not a readable ONNX network (truncated or corrupt?)");
  }
  try {
    forward(*net, cv::Mat(kInputHeight, kInputWidth, CV_8UC1, cv::Scalar(0)));
  } catch (const InputError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw modelError(path, "the network does not run on a [1,3,480,640] input");
  }
  free_.push_back(std::move(net));
}

XFeatModel::~XFeatModel() = default;

std::unique_ptr<cv::dnn::Net> XFeatModel::makeNet() const {
  auto net = std::make_unique<cv::dnn::Net>(cv::dnn::readNetFromONNX(bytes_.data(), bytes_.size()));
  if (net->empty()) throw cv::Exception(0, "empty network", "makeNet", "xfeat_model.cpp", __LINE__);
  net->setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net->setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

NetworkOutput XFeatModel::forward(cv::dnn::Net& net, const cv::Mat& gray) const {
  cv::Mat rgb;
  cv::Mat channels[] = {gray, gray, gray};
  cv::merge(channels, 3, rgb);
  net.setInput(cv::dnn::blobFromImage(rgb, 1.0 / 255.0));
  std::vector<cv::Mat> outs;
  net.forward(outs, net.getUnconnectedOutLayersNames());
  auto assigned = assignOutputs(outs);
  if (!assigned) throw modelError(path_, "the network's outputs are " + shapesText(outs));
  return *assigned;
}

NetworkOutput XFeatModel::run(const cv::Mat& gray, int threads) const {
  require(gray.type() == CV_8UC1 && gray.cols == kInputWidth && gray.rows == kInputHeight,
          "xfeat: the network takes a 640x480 8-bit image");
  std::unique_ptr<cv::dnn::Net> net;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!free_.empty()) {
      net = std::move(free_.back());
      free_.pop_back();
    }
  }
  if (!net) net = makeNet();
  std::optional<tbb::global_control> limit;
  if (threads > 0)
    limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  NetworkOutput out = forward(*net, gray);
  limit.reset();
  std::lock_guard<std::mutex> lock(mutex_);
  free_.push_back(std::move(net));
  return out;
}

std::shared_ptr<const XFeatModel> XFeatModel::load(const fs::path& path) {
  static std::mutex cache_mutex;
  static std::map<std::tuple<std::string, uintmax_t, fs::file_time_type>,
                  std::shared_ptr<const XFeatModel>>
      cache;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw modelError(path, "model file not found");
  const auto key =
      std::make_tuple(fs::absolute(path).string(), fs::file_size(path), fs::last_write_time(path));
  std::lock_guard<std::mutex> lock(cache_mutex);
  auto& slot = cache[key];
  if (!slot) slot = std::make_shared<const XFeatModel>(path);
  return slot;
}

}  // namespace semloc::xfeat
