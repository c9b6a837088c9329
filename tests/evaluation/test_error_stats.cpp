#include <gtest/gtest.h>

#include <vector>

#include "semloc/evaluation/error_stats.h"

namespace semloc {
namespace {

TEST(ErrorStats, MedianIsTheMiddleOrTheMeanOfTheTwoMiddle) {
  EXPECT_EQ(ErrorStats::of({}).median, 0.0);
  EXPECT_EQ(ErrorStats::of({2.0}).median, 2.0);
  EXPECT_EQ(ErrorStats::of({0.3, 0.1, 0.2}).median, 0.2);
  EXPECT_EQ(ErrorStats::of({4.0, 1.0, 3.0, 2.0}).median, 2.5);
  EXPECT_EQ(ErrorStats::of({0.1, 7.5, 7.5, -2.0}).median, 0.5 * (0.1 + 7.5));
}

}  // namespace
}  // namespace semloc
