#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace semloc::surf {

// Bounds and retries of the dynamic Hessian threshold (the Astrobee localizer's values). These
// bounds are semloc's one default of the dynamic threshold (ExtractorOptions::surfDynamic()).
struct DynamicThresholdOptions {
  int min_features = 1000;
  int max_features = 5000;
  double min_threshold = 1.1;  // the threshold never goes below / above these
  double max_threshold = 1000;
  int max_detections = 5;  // sequential method: detections per frame
  double too_few_factor = 0.9;
  double too_many_factor = 1.1;

  void Check() const;  // throws OptionError
};

// The reference (sequential) method, as Astrobee's dynamic SURF detector: detect at the current
// threshold; with fewer than min features multiply it by 0.9, with more than max by 1.1 (bounded
// to [min_threshold, max_threshold]) and detect again, up to max_detections times. The adjusted
// threshold carries over to the next frame, so frames must be processed in order: this object
// holds that state and is not thread-safe by itself (SurfFeature2D guards it with a mutex).
class SequentialThreshold {
 public:
  SequentialThreshold(const DynamicThresholdOptions& options, double initial_threshold);

  // Runs the sequence for one frame. count_at(t) = number of features detected at threshold t.
  // Returns the threshold of the last detection (whose features the frame keeps); thresholds()
  // then lists the thresholds of this frame's detections, in order, and threshold() the one the
  // next frame starts from.
  double run(const std::function<size_t(double)>& count_at);

  double threshold() const { return threshold_; }
  const std::vector<double>& thresholds() const { return tried_; }
  // The lowest threshold the next run() can try (to prepare the responses once per frame).
  double lowestNext() const;

 private:
  DynamicThresholdOptions options_;
  double threshold_;
  std::vector<double> tried_;
};

// The default (stateless, one-pass) method: given the acceptance of the candidates in order of
// decreasing response, keeps the count in [min, max]: all candidates above `base` when their
// number is in range, else the min (or max) strongest; all of them when fewer than min exist.
// accept(k) says whether candidate k yields a feature; responses[k] is non-increasing.
// Returns the indices of the kept candidates.
std::vector<size_t> selectOnePass(const std::vector<float>& responses, double base,
                                  const DynamicThresholdOptions& options,
                                  const std::function<bool(size_t)>& accept);

}  // namespace semloc::surf
