#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "semloc/estimators/ransac_bound.h"

namespace semloc {
namespace {

// 4 inliers among 600 correspondences: the bound is about 3.5e9 samples, beyond an int. Cast
// to int it became INT_MIN and P3P RANSAC stopped after its first sample; it must be the cap.
TEST(RansacBound, FewInliersAmongManyIsTheCapNotAnOverflow) {
  EXPECT_EQ(ransacSamplesNeeded(4.0 / 600, 4, 0.999, 1000), 1000);
  EXPECT_EQ(ransacSamplesNeeded(4.0 / 600, 4, 0.999, std::numeric_limits<int>::max()),
            std::numeric_limits<int>::max());
  EXPECT_EQ(ransacSamplesNeeded(0.0, 4, 0.999, 1000), 1000);  // no inlier yet: never stop early
}

TEST(RansacBound, TheTextbookValues) {
  // Half inliers, 4-point samples, 99.9%: log(0.001) / log(1 - 1/16) = 107.03 -> 108.
  EXPECT_EQ(ransacSamplesNeeded(0.5, 4, 0.999, 1000), 108);
  EXPECT_EQ(ransacSamplesNeeded(0.5, 4, 0.999, 50), 50);   // clamped to the maximum
  EXPECT_EQ(ransacSamplesNeeded(1.0, 4, 0.999, 1000), 0);  // every sample is all inliers
  // 2-point samples (the rotation-only model), 80% inliers: log(1e-5) / log(0.36) = 11.27.
  EXPECT_EQ(ransacSamplesNeeded(0.8, 2, 1 - 1e-5, 1000), 12);
}

}  // namespace
}  // namespace semloc
