#include "semloc/estimators/ransac_bound.h"

#include <algorithm>
#include <cmath>

namespace semloc {

void drawDistinctSample(Random& rng, size_t n, int size, size_t* idx) {
  for (int k = 0; k < size; ++k) {
    bool fresh;
    do {
      idx[k] = rng.uniformIndex(n);
      fresh = true;
      for (int j = 0; j < k; ++j) fresh = fresh && idx[j] != idx[k];
    } while (!fresh);
  }
}

int ransacSamplesNeeded(double inlier_ratio, int sample_size, double confidence,
                        int max_iterations) {
  double all_inliers = 1;  // inlier_ratio^sample_size, multiplied out as the estimators did
  for (int k = 0; k < sample_size; ++k) all_inliers *= inlier_ratio;
  const double p_fail = 1 - all_inliers;
  if (p_fail <= 0) return 0;
  if (p_fail >= 1) return max_iterations;
  const double needed = std::ceil(std::log(1 - confidence) / std::log(p_fail));
  if (!(needed < max_iterations)) return max_iterations;  // also NaN
  return std::max(0, static_cast<int>(needed));
}

}  // namespace semloc
