#include "semloc/features/surf/dynamic_threshold.h"

#include <algorithm>
#include <cmath>

#include "semloc/util/error.h"

namespace semloc::surf {

void DynamicThresholdOptions::Check() const {
  require(min_features > 0 && max_features >= min_features,
          "dynamic threshold needs 0 < MIN <= MAX");
  require(min_threshold > 0 && max_threshold >= min_threshold,
          "dynamic threshold bounds need 0 < min_threshold <= max_threshold");
  require(max_detections >= 1, "dynamic threshold needs max_detections >= 1");
  require(too_few_factor > 0 && too_few_factor < 1 && too_many_factor > 1,
          "dynamic threshold factors need 0 < too_few < 1 < too_many");
}

SequentialThreshold::SequentialThreshold(const DynamicThresholdOptions& options,
                                         double initial_threshold)
    : options_(options),
      threshold_(std::clamp(initial_threshold, options.min_threshold, options.max_threshold)) {
  options_.Check();
}

double SequentialThreshold::lowestNext() const {
  double t = threshold_;
  for (int i = 1; i < options_.max_detections; ++i) t *= options_.too_few_factor;
  return std::max(t, options_.min_threshold);
}

double SequentialThreshold::run(const std::function<size_t(double)>& count_at) {
  tried_.clear();
  double used = threshold_;
  for (int d = 0; d < options_.max_detections; ++d) {
    used = threshold_;
    tried_.push_back(used);
    const size_t n = count_at(used);
    if (n < static_cast<size_t>(options_.min_features)) {
      threshold_ = std::max(threshold_ * options_.too_few_factor, options_.min_threshold);
    } else if (n > static_cast<size_t>(options_.max_features)) {
      threshold_ = std::min(threshold_ * options_.too_many_factor, options_.max_threshold);
    } else {
      break;
    }
  }
  return used;
}

std::vector<size_t> selectOnePass(const std::vector<float>& responses, double base,
                                  const DynamicThresholdOptions& options,
                                  const std::function<bool(size_t)>& accept) {
  std::vector<size_t> kept;
  const size_t lo = static_cast<size_t>(options.min_features);
  const size_t hi = static_cast<size_t>(options.max_features);
  for (size_t k = 0; k < responses.size(); ++k) {
    if (kept.size() >= hi) break;
    if (!(responses[k] > base) && kept.size() >= lo) break;
    if (!(responses[k] > options.min_threshold)) break;
    if (accept(k)) kept.push_back(k);
  }
  return kept;
}

}  // namespace semloc::surf
