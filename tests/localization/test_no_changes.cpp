// Issue 6's accuracy check: synthetic 640x480, `--changes none`, sequences td_yaw and
// iva_kibo_trans, default detections, the default 200-frame survey as the map: >= 95% of frames
// within 0.3 m and 5 deg in `baseline` and in `semantic-fallback`, median position error < 3 cm
// and median rotation error < 0.5 deg. Fewer query frames than the demo (cost), same scene.
// Issue 13: `semantic` with the ground-truth boxes (detections_gt.json) on the same scene.
#include <gtest/gtest.h>

#include "semloc/localization/sequence_localizer.h"
#include "semloc/semantic/detections.h"
#include "support/synth_map_fixture.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

constexpr int kQueryFrames = 10;

const test::SynthMapFixture& noChange() {
  static const test::SynthMapFixture f("nochange", [] {
    SynthOptions o;
    o.sequences = {"td_yaw", "iva_kibo_trans"};
    o.frames = kQueryFrames;
    o.changes = ChangeLevel::kNone;
    o.stats_frames = 0;
    return o;
  }());
  return f;
}

TEST(LocalizationNoChanges, BaselineAndSemanticFallbackMeetTheAccuracyCheck) {
  for (LocalizationMode mode : {LocalizationMode::kBaseline, LocalizationMode::kSemanticFallback}) {
    LocalizerOptions o;
    o.mode = mode;
    const Localizer loc(noChange().map, o);
    for (const auto& q : noChange().queries) {
      ASSERT_TRUE(q.detections.has_value());
      const LocalizationSummary s =
          summarize(localizeSequence(loc, q, q.detections ? &*q.detections : nullptr, 0));
      SCOPED_TRACE(localizationModeName(mode) + " on " + q.name + ": " + s.toText());
      ASSERT_EQ(s.with_groundtruth, kQueryFrames);
      EXPECT_GE(s.success_rate, 0.95);
      EXPECT_LT(s.median_error_m, 0.03);
      EXPECT_LT(s.median_error_deg, 0.5);
    }
  }
  // One fixture per test process: the semantic check shares this test.
  LocalizerOptions o;
  o.mode = LocalizationMode::kSemantic;
  const Localizer loc(noChange().map, o);
  for (const auto& q : noChange().queries) {
    const DetectionSet gt = loadDetections(noChange().dir / q.name / "detections_gt.json");
    const LocalizationSummary s = summarize(localizeSequence(loc, q, &gt, 0));
    SCOPED_TRACE("semantic (ground-truth boxes) on " + q.name + ": " + s.toText());
    ASSERT_EQ(s.with_groundtruth, kQueryFrames);
    // Generator version 1 (items 1-6 of issue 13): td_yaw 5 of 10, iva_kibo_trans 0 of 10 (all
    // its localized frames ~180 deg off, onto the opposite wall's pixel-identical lights).
    // Version 2 (`semloc localize --mode semantic --detections detections_gt.json` on this
    // fixture's dataset and map, docs/RESULTS.md): td_yaw 7 of 10 and iva_kibo_trans 5 of 10,
    // every localized frame within the bounds; the others have too few inliers. Asserted with a
    // margin of two frames.
    EXPECT_GE(s.success_rate, q.name == "td_yaw" ? 0.5 : 0.3);
    EXPECT_LE(s.confidently_wrong, 1);
  }
}

}  // namespace
}  // namespace semloc
