// The one relative-pose statistics of `semloc relpose` and the relative-pose experiment.
#include <gtest/gtest.h>

#include <vector>

#include "semloc/pipeline/relpose_stats.h"

namespace semloc {
namespace {

TwoViewEvaluation evaluation(bool estimated, bool accurate, bool rotation_only, double rotation_deg,
                             double heading_deg, double correct_ratio) {
  TwoViewEvaluation e;
  e.estimated = estimated;
  e.accurate = accurate;
  e.rotation_only = rotation_only;
  e.rotation_deg = rotation_deg;
  e.heading_deg = heading_deg;
  e.correct_ratio = correct_ratio;
  return e;
}

TEST(RelposeGroupStats, ErrorsOverEstimatedPairsRatiosOverAll) {
  const std::vector<TwoViewEvaluation> evals = {
      evaluation(true, true, false, 1.0, 4.0, 0.5),     // with a baseline
      evaluation(true, false, false, 3.0, 10.0, 0.25),  // with a baseline
      evaluation(true, true, true, 2.0, 0.0, 1.0),      // rotation-only: no heading
      evaluation(false, false, false, 0.0, 0.0, 0.0)};  // not estimated: only its ratio counts
  std::vector<const TwoViewEvaluation*> group;
  for (const auto& e : evals) group.push_back(&e);
  const RelposeGroupStats g = relposeGroupStats(group);
  EXPECT_EQ(g.pairs, 4);
  EXPECT_EQ(g.estimated, 3);
  EXPECT_EQ(g.accurate, 2);
  EXPECT_DOUBLE_EQ(g.mean_rotation_deg, 2.0);
  EXPECT_DOUBLE_EQ(g.median_rotation_deg, 2.0);
  EXPECT_DOUBLE_EQ(g.mean_heading_deg, 7.0);
  EXPECT_DOUBLE_EQ(g.median_heading_deg, 7.0);
  EXPECT_DOUBLE_EQ(g.mean_correct_ratio, 0.4375);
  // Over all pairs, the pair without an estimate counts as the worst error: rotations
  // {1, 3, 2, 180}, headings {4, 10, 90} (the rotation-only pair has no heading).
  EXPECT_DOUBLE_EQ(g.median_all_rotation_deg, 2.5);
  EXPECT_DOUBLE_EQ(g.median_all_heading_deg, 10.0);
}

TEST(RelposeGroupStats, EmptyGroupIsZeros) {
  const RelposeGroupStats g = relposeGroupStats({});
  EXPECT_EQ(g.pairs, 0);
  EXPECT_EQ(g.estimated, 0);
  EXPECT_EQ(g.mean_rotation_deg, 0.0);
  EXPECT_EQ(g.median_heading_deg, 0.0);
  EXPECT_EQ(g.mean_correct_ratio, 0.0);
}

}  // namespace
}  // namespace semloc
