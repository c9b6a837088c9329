// Realism statistics on the default scene (reduced frame counts): a share of the features on the
// rack fronts and inside static-class boxes, static boxes covering part of the image, changed
// rack fronts and objects prominent in heavy queries, and a moved object that matches the map
// consistently at its old place; static instances that do not all look alike.
#include <gtest/gtest.h>

#include "semloc/features/extractor.h"
#include "semloc/synth/generator.h"
#include "semloc/synth/lookalike.h"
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
  // Version 2 puts more, and more textured, static objects on the walls: the rack fronts carry
  // about 30 % of the features (52-59 % in version 1).
  EXPECT_GT(st.wall_share, 0.2);
  EXPECT_GE(st.static_box_share, 0.15);
  EXPECT_LE(st.static_box_share, 0.45);
  EXPECT_GE(st.static_area_share, 0.08);
  EXPECT_GT(st.heavy_frames, 0);
  EXPECT_GE(st.changed_share_heavy, 0.15);
  EXPECT_EQ(st.query_level, "heavy");
  // The rack fronts change: the issue asks >= 35 % on the full default dataset (39.1 %); this
  // reduced run gives 36.5 %.
  EXPECT_GE(st.changed_rack_share, 0.3);
  EXPECT_GT(st.kind_features_per_mpix.count("rack_change"), 0u);
  EXPECT_GE(st.moved_object_inliers, 20);
}

// Every static instance has its own appearance: another instance of the class matches at most
// half as often as a second view of the same instance.
TEST(SynthRealism, StaticInstancesAreDistinct) {
  const SynthGenerator gen(test::smallSynthOptions({"td_yaw"}, 1, 2));
  ExtractorOptions eo;
  eo.name = "sift";
  const auto sift = createExtractor(eo);
  const auto la = lookAlikeness(gen.world(), gen.world().year0, *sift, 5);
  for (const std::string kind : {"handrail", "vent", "light", "sign"}) {
    ASSERT_TRUE(la.count(kind)) << kind;
    const LookAlike& l = la.at(kind);
    EXPECT_GE(l.instances, 2) << kind;
    EXPECT_GT(l.same, 0.2) << kind;
    EXPECT_LE(l.different, 0.5 * l.same) << kind;
  }
}

}  // namespace
}  // namespace semloc
