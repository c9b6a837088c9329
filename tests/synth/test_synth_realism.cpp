// Realism statistics on the default scene (reduced frame counts): features mostly on walls, a
// share inside static-class boxes, changed objects prominent in heavy queries, and a moved object
// that matches the map consistently at its old place.
#include <gtest/gtest.h>

#include "semloc/synth/generator.h"
#include "synth/synth_test_util.h"

namespace semloc {
namespace {

TEST(SynthRealism, DefaultSceneStatistics) {
  test::TempDir tmp;
  SynthOptions o;  // the default scene
  o.frames = 4;
  o.map_frames = 24;
  o.stats_frames = 2;
  o.threads = 2;
  const SynthSummary s = generateSynthDataset(o, tmp / "d");
  const RealismStats& st = s.stats;
  SCOPED_TRACE(st.toText());
  EXPECT_EQ(st.frames, 2 * 9);
  EXPECT_GT(st.features_per_frame, 300);
  EXPECT_GT(st.wall_share, 0.4);
  EXPECT_GE(st.static_box_share, 0.15);
  EXPECT_LE(st.static_box_share, 0.45);
  EXPECT_GT(st.heavy_frames, 0);
  EXPECT_GE(st.changed_share_heavy, 0.15);
  EXPECT_GE(st.moved_object_inliers, 20);
}

}  // namespace
}  // namespace semloc
