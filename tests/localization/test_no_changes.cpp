// Issue 6's accuracy check: synthetic 640x480, `--changes none`, sequences td_yaw and
// iva_kibo_trans, default detections, the default 200-frame survey as the map: >= 95% of frames
// within 0.3 m and 5 deg in `baseline` and in `semantic-fallback`, median position error < 3 cm
// and median rotation error < 0.5 deg. Fewer query frames than the demo (cost), same scene.
#include <gtest/gtest.h>

#include "semloc/localization/sequence_localizer.h"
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
}

}  // namespace
}  // namespace semloc
