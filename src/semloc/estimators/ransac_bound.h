#pragma once

#include <cstddef>

#include "semloc/util/random.h"

namespace semloc {

// A minimal sample: `size` distinct indices in [0, n) (n >= size), each drawn uniformly and
// redrawn while it repeats an earlier one.
void drawDistinctSample(Random& rng, size_t n, int size, size_t* idx);

// The RANSAC stopping bound: how many samples of `sample_size` correspondences must be drawn
// so that one of them is all inliers with probability `confidence`, when a share
// `inlier_ratio` of the correspondences are inliers: ceil(log(1 - confidence) /
// log(1 - inlier_ratio^sample_size)), clamped to [0, max_iterations]. Computed in double: with
// few inliers among many correspondences (4 of 600) the bound is far beyond an int.
int ransacSamplesNeeded(double inlier_ratio, int sample_size, double confidence,
                        int max_iterations);

}  // namespace semloc
