#pragma once

#include <memory>
#include <mutex>
#include <opencv2/features2d.hpp>
#include <vector>

#include "semloc/features/surf/descriptor.h"
#include "semloc/features/surf/dynamic_threshold.h"

namespace semloc::surf {

// How the Hessian threshold is chosen.
enum class ThresholdMode {
  kFixed,       // hessian_threshold
  kOnePass,     // stateless dynamic threshold (default when dynamic bounds are set)
  kSequential,  // Astrobee's sequential dynamic threshold (carries state across frames)
};

struct SurfOptions {
  double hessian_threshold = 400;  // det threshold (fixed mode; start / base of dynamic modes)
  int octaves = 4;
  int layers = 3;         // per octave
  bool extended = false;  // 128-D descriptor
  bool upright = false;   // no orientation (angle 270, as the reference)
  ThresholdMode mode = ThresholdMode::kFixed;
  DynamicThresholdOptions dynamic;
  PatchSampling sampling = PatchSampling::kIntegral;  // descriptor patch (see descriptor.h)
  int max_keypoints = 0;  // > 0: keep the N strongest (after the threshold)
  int threads = 1;        // > 1: TBB worker threads (only where semloc is built with TBB)

  void Check() const;  // throws OptionError
};

// What a detection did (for the CLI and the tests).
struct SurfStats {
  double threshold = 0;            // threshold of the kept features
  std::vector<double> thresholds;  // sequential mode: this frame's detections
  size_t candidates = 0;           // extrema above the lowest threshold considered
};

// semloc's SURF (Bay et al., CVIU 2008) as a cv::Feature2D: detect, compute and
// detectAndCompute with a mask. Keypoints follow OpenCV's conventions (size = interpolated box
// filter side, angle in degrees, octave, class_id = Laplacian sign); descriptors are CV_32F,
// 64 or 128 columns, unit norm, matched with NORM_L2.
//
// Fixed and one-pass modes are stateless: detectAndCompute may be called from many threads.
// The sequential mode carries the threshold from frame to frame; calls are serialised by an
// internal mutex, and the results depend on the order of the frames.
class SurfFeature2D : public cv::Feature2D {
 public:
  explicit SurfFeature2D(const SurfOptions& options = SurfOptions());
  static cv::Ptr<SurfFeature2D> create(const SurfOptions& options = SurfOptions());

  void detectAndCompute(cv::InputArray image, cv::InputArray mask,
                        std::vector<cv::KeyPoint>& keypoints, cv::OutputArray descriptors,
                        bool useProvidedKeypoints = false) override;
  int descriptorSize() const override { return options_.extended ? 128 : 64; }
  int descriptorType() const override { return CV_32F; }
  int defaultNorm() const override { return cv::NORM_L2; }
  cv::String getDefaultName() const override { return "Feature2D.SEMLOC_SURF"; }

  // The const, re-entrant core of detectAndCompute for the stateless modes (throws
  // OptionError in sequential mode). gray: CV_8UC1; mask: empty or CV_8UC1 of the same size.
  void run(const cv::Mat& gray, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints,
           cv::Mat* descriptors, bool use_provided, SurfStats* stats = nullptr) const;

  const SurfOptions& options() const { return options_; }
  // Sequential mode: the threshold the next frame starts from.
  double currentThreshold() const;
  // Statistics of the last detectAndCompute call (any mode).
  SurfStats lastStats() const;

 private:
  void runSequential(const cv::Mat& gray, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints,
                     cv::Mat* descriptors, SurfStats* stats);

  SurfOptions options_;
  mutable std::mutex mutex_;
  std::unique_ptr<SequentialThreshold> sequential_;  // guarded by mutex_
  SurfStats last_;                                   // guarded by mutex_
};

}  // namespace semloc::surf
