#include "semloc/features/surf/surf.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "semloc/features/surf/descriptor.h"
#include "semloc/features/surf/detector.h"
#include "semloc/features/surf/hessian.h"
#include "semloc/features/surf/integral_image.h"
#include "semloc/util/error.h"

#ifdef SEMLOC_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#endif

namespace semloc::surf {

void SurfOptions::Check() const {
  require(hessian_threshold >= 0, "surf: hessian threshold must be >= 0");
  require(octaves >= 1 && octaves <= 8, "surf: octaves must be in [1, 8]");
  require(layers >= 1 && layers <= 8, "surf: layers must be in [1, 8]");
  require(threads >= 1, "surf: threads must be >= 1");
  require(max_keypoints >= 0, "surf: max_keypoints must be >= 0");
#ifndef SEMLOC_HAVE_TBB
  require(threads == 1, "surf: threads > 1 needs semloc built with TBB");
#endif
  if (mode != ThresholdMode::kFixed) dynamic.Check();
}

namespace {

// Runs body(k) for k in [0, n), on `threads` TBB workers when available.
template <typename F>
void forEach(size_t n, int threads, const F& body) {
#ifdef SEMLOC_HAVE_TBB
  if (threads > 1 && n > 1) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<size_t>(threads));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k < r.end(); ++k) body(k);
    });
    return;
  }
#else
  (void)threads;
#endif
  for (size_t k = 0; k < n; ++k) body(k);
}

bool insideMask(const cv::Mat& mask, const cv::Point2f& p) {
  if (mask.empty()) return true;
  const int x = cvRound(p.x), y = cvRound(p.y);
  if (x < 0 || y < 0 || x >= mask.cols || y >= mask.rows) return false;
  return mask.at<uint8_t>(y, x) != 0;
}

// Per-thread storage of the Hessian responses, reused from call to call.
HessianPyramid& pyramidStorage() {
  static thread_local HessianPyramid storage;
  return storage;
}

// One frame's responses and extrema, and the lazily evaluated fate of each extremum
// (interpolation, mask, orientation).
class Frame {
 public:
  Frame(const cv::Mat& gray, const cv::Mat& mask, const SurfOptions& o)
      : mask_(mask), integral_(gray), describer_(o.extended, o.upright, o.sampling) {
    ScaleSpaceLayout layout;
    layout.octaves = o.octaves;
    layout.layers = o.layers;
    // The responses' storage is reused from call to call on each thread (no page faults).
    pyramid_ = std::move(pyramidStorage());
    if (!mask.empty()) {
      pyramidGeometry(layout, &pyramid_);
      cells_ = maskCells(pyramid_, mask);
    }
    computeHessian(integral_, layout, mask.empty() ? nullptr : &cells_, &pyramid_, false);
  }

  // (Re)finds the extrema above `lowest` (any threshold used later must be >= lowest).
  void findAbove(float lowest) {
    extrema_ = detectExtrema(&pyramid_, integral_, lowest, mask_.empty() ? nullptr : &cells_);
    responses_.clear();
    responses_.reserve(extrema_.size());
    for (const auto& e : extrema_) responses_.push_back(e.response);
    state_.assign(extrema_.size(), 0);
    keypoints_.resize(extrema_.size());
  }

  ~Frame() { pyramidStorage() = std::move(pyramid_); }
  Frame(const Frame&) = delete;
  Frame& operator=(const Frame&) = delete;
  size_t size() const { return extrema_.size(); }
  const std::vector<float>& responses() const { return responses_; }
  const IntegralImage& integral() const { return integral_; }
  const SurfDescriber& describer() const { return describer_; }

  bool accept(size_t k) {
    if (state_[k] == 0) {
      cv::KeyPoint& kp = keypoints_[k];
      const bool ok = refineExtremum(pyramid_, integral_, extrema_[k], &kp) &&
                      insideMask(mask_, kp.pt) && describer_.orient(integral_, kp);
      state_[k] = ok ? 1 : 2;
    }
    return state_[k] == 1;
  }
  const cv::KeyPoint& keypoint(size_t k) const { return keypoints_[k]; }

  // Accepted keypoints with response > threshold, in order. threads > 1: the candidates are
  // evaluated (interpolation, mask, orientation) on TBB workers first; each writes only its own
  // slot, so the result is the same for any thread count.
  std::vector<size_t> above(double threshold, int threads = 1) {
    size_t n = 0;
    while (n < extrema_.size() && responses_[n] > threshold) ++n;
    if (threads > 1) forEach(n, threads, [&](size_t k) { accept(k); });
    std::vector<size_t> out;
    for (size_t k = 0; k < n; ++k)
      if (accept(k)) out.push_back(k);
    return out;
  }

 private:
  cv::Mat mask_;
  IntegralImage integral_;
  SurfDescriber describer_;
  std::vector<OctaveCells> cells_;
  HessianPyramid pyramid_;
  std::vector<Extremum> extrema_;
  std::vector<float> responses_;
  std::vector<uint8_t> state_;  // 0 = not evaluated, 1 = accepted, 2 = rejected
  std::vector<cv::KeyPoint> keypoints_;
};

void describeAll(const cv::Mat& gray, const IntegralImage& integral, const SurfDescriber& d,
                 const SurfOptions& o, const std::vector<cv::KeyPoint>& kps, cv::Mat* descriptors) {
  descriptors->create(static_cast<int>(kps.size()), d.size(), CV_32F);
  forEach(kps.size(), o.threads, [&](size_t k) {
    d.describe(gray, integral, kps[k], descriptors->ptr<float>(static_cast<int>(k)));
  });
}

void checkInputs(const cv::Mat& gray, const cv::Mat& mask) {
  if (gray.empty() || gray.type() != CV_8UC1)
    throw InputError("surf: expects a non-empty 8-bit grayscale image");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != gray.size()))
    throw InputError("surf: the mask must be 8-bit and of the image's size");
}

}  // namespace

SurfFeature2D::SurfFeature2D(const SurfOptions& options) : options_(options) {
  options_.Check();
  if (options_.mode == ThresholdMode::kSequential)
    sequential_ =
        std::make_unique<SequentialThreshold>(options_.dynamic, options_.hessian_threshold);
}

cv::Ptr<SurfFeature2D> SurfFeature2D::create(const SurfOptions& options) {
  return cv::makePtr<SurfFeature2D>(options);
}

void SurfFeature2D::run(const cv::Mat& gray, const cv::Mat& mask,
                        std::vector<cv::KeyPoint>& keypoints, cv::Mat* descriptors,
                        bool use_provided, SurfStats* stats) const {
  checkInputs(gray, mask);
  SurfStats st;
  if (use_provided) {
    const IntegralImage integral(gray);
    const SurfDescriber d(options_.extended, options_.upright, options_.sampling);
    std::vector<cv::KeyPoint> kept;
    for (cv::KeyPoint kp : keypoints)
      if (kp.size > 0 && d.orient(integral, kp)) kept.push_back(kp);
    keypoints = std::move(kept);
    if (descriptors) describeAll(gray, integral, d, options_, keypoints, descriptors);
    if (stats) *stats = st;
    return;
  }
  require(options_.mode != ThresholdMode::kSequential,
          "surf: the sequential dynamic threshold needs detectAndCompute (it carries state)");
  const bool dynamic = options_.mode == ThresholdMode::kOnePass;
  Frame frame(gray, mask, options_);
  // Extrema above the base threshold first; in one-pass mode, when they give fewer than the
  // minimum, those above the lowest threshold (from the same responses).
  const float base = static_cast<float>(
      dynamic ? std::max(options_.hessian_threshold, options_.dynamic.min_threshold)
              : options_.hessian_threshold);
  frame.findAbove(base);
  std::vector<size_t> kept;
  if (dynamic) {
    auto select = [&] {
      return selectOnePass(frame.responses(), options_.hessian_threshold, options_.dynamic,
                           [&](size_t k) { return frame.accept(k); });
    };
    kept = select();
    if (kept.size() < static_cast<size_t>(options_.dynamic.min_features) &&
        base > options_.dynamic.min_threshold) {
      frame.findAbove(static_cast<float>(options_.dynamic.min_threshold));
      kept = select();
    }
  } else {
    kept = frame.above(options_.hessian_threshold, options_.threads);
  }
  if (options_.max_keypoints > 0 && kept.size() > static_cast<size_t>(options_.max_keypoints))
    kept.resize(static_cast<size_t>(options_.max_keypoints));
  keypoints.clear();
  keypoints.reserve(kept.size());
  for (size_t k : kept) keypoints.push_back(frame.keypoint(k));
  st.candidates = frame.size();
  st.threshold = options_.hessian_threshold;
  if (dynamic) {
    // The effective threshold: the base one when its count is in range, else the response of
    // the weakest kept feature (or the lowest threshold when all were taken).
    const size_t n = kept.size();
    if (n < static_cast<size_t>(options_.dynamic.min_features) || n == 0)
      st.threshold = options_.dynamic.min_threshold;
    else if (n < static_cast<size_t>(options_.dynamic.max_features) &&
             frame.responses()[kept.back()] > options_.hessian_threshold)
      st.threshold = options_.hessian_threshold;
    else
      st.threshold = frame.responses()[kept.back()];
  }
  if (descriptors)
    describeAll(gray, frame.integral(), frame.describer(), options_, keypoints, descriptors);
  if (stats) *stats = st;
}

void SurfFeature2D::runSequential(const cv::Mat& gray, const cv::Mat& mask,
                                  std::vector<cv::KeyPoint>& keypoints, cv::Mat* descriptors,
                                  SurfStats* stats) {
  checkInputs(gray, mask);
  // The responses do not depend on the threshold: compute them once for the lowest threshold
  // this frame can try, then each "detection" of the sequence is a cut of the same extrema,
  // identical to detecting again from scratch.
  Frame frame(gray, mask, options_);
  frame.findAbove(static_cast<float>(sequential_->lowestNext()));
  const double used = sequential_->run([&](double t) { return frame.above(t).size(); });
  const auto kept = frame.above(used);
  keypoints.clear();
  for (size_t k : kept) keypoints.push_back(frame.keypoint(k));
  if (descriptors)
    describeAll(gray, frame.integral(), frame.describer(), options_, keypoints, descriptors);
  stats->threshold = used;
  stats->thresholds = sequential_->thresholds();
  stats->candidates = frame.size();
}

void SurfFeature2D::detectAndCompute(cv::InputArray image, cv::InputArray mask_in,
                                     std::vector<cv::KeyPoint>& keypoints,
                                     cv::OutputArray descriptors, bool useProvidedKeypoints) {
  cv::Mat gray = image.getMat();
  if (gray.type() == CV_8UC3) cv::cvtColor(gray, gray, cv::COLOR_BGR2GRAY);
  cv::Mat mask = mask_in.getMat();
  const bool want = descriptors.needed();
  cv::Mat desc;
  SurfStats st;
  if (options_.mode == ThresholdMode::kSequential && !useProvidedKeypoints) {
    std::lock_guard<std::mutex> lock(mutex_);
    runSequential(gray, mask, keypoints, want ? &desc : nullptr, &st);
    last_ = st;
  } else {
    run(gray, mask, keypoints, want ? &desc : nullptr, useProvidedKeypoints, &st);
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = st;
  }
  if (want) desc.copyTo(descriptors);
}

double SurfFeature2D::currentThreshold() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sequential_ ? sequential_->threshold() : options_.hessian_threshold;
}

SurfStats SurfFeature2D::lastStats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_;
}

}  // namespace semloc::surf
