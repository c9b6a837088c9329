// "The benchmark bites" (issue 6, updated for generator version 2): on a small synthetic scene
// with `--changes heavy`, the baseline relocalizer fails on most frames. A small dataset
// (iva_kibo_trans, the sequence where the baseline fails most, few frames) and a small map from the
// survey, made once.
#include <gtest/gtest.h>

#include "semloc/localization/sequence_localizer.h"
#include "support/synth_map_fixture.h"
#include "support/test_paths.h"
#include "synth/synth_test_util.h"

namespace semloc {
namespace {

constexpr int kQueryFrames = 10;
constexpr int kSurveyFrames = 80;  // fewer: too sparse a map to localize at all

const test::SynthMapFixture& heavy() {
  static const test::SynthMapFixture f("heavy", [] {
    SynthOptions o = test::smallSynthOptions({"iva_kibo_trans"}, kQueryFrames, kSurveyFrames);
    o.changes = ChangeLevel::kHeavy;  // the shipped ISS textures (smallSynthOptions)
    return o;
  }());
  return f;
}

LocalizationSummary runMode(LocalizationMode mode, bool with_detections = true) {
  LocalizerOptions o;
  o.mode = mode;
  const Localizer loc(heavy().map, o);
  const auto& q = heavy().queries.front();
  const DetectionSet* dets = with_detections && q.detections ? &*q.detections : nullptr;
  return summarize(localizeSequence(loc, q, dets, 2));
}

TEST(LocalizationHeavyChanges, BaselineFailsOnMostFrames) {
  // Generator version 2 (issue 12): the baseline is no longer fooled into confident ~180 deg
  // flips by look-alike objects on the opposite wall (every static instance now looks different);
  // the changed rack fronts make it fail to localize instead. Measured when written: baseline
  // 4/10 within bounds, 0 confidently wrong; semantic 7/10 (1), semantic-fallback 6/10 (1),
  // exclude-movable 7/10 (0). The version-1 assertion "baseline >= 4 confidently wrong, every
  // semantic mode fewer" no longer holds and was dropped rather than tuned for.
  ASSERT_TRUE(heavy().queries.front().detections.has_value());
  const LocalizationSummary base = runMode(LocalizationMode::kBaseline);
  SCOPED_TRACE("baseline: " + base.toText());
  ASSERT_EQ(base.with_groundtruth, kQueryFrames);
  EXPECT_LE(base.success_rate, 0.5);  // the changes bite
  // Every semantic mode localizes at least about half of the frames it did when written
  // (issue 13): a mode that localizes nothing must fail here.
  const std::vector<std::pair<LocalizationMode, double>> min_success = {
      {LocalizationMode::kSemantic, 0.35},
      {LocalizationMode::kSemanticFallback, 0.3},
      {LocalizationMode::kExcludeMovable, 0.35}};
  for (const auto& [mode, min_rate] : min_success) {
    const LocalizationSummary s = runMode(mode);
    SCOPED_TRACE(localizationModeName(mode) + ": " + s.toText());
    EXPECT_GE(s.success_rate, min_rate);
  }
}

// Issue 14's checks. Measured when written: baseline 4/10 within bounds (0 confidently wrong);
// semantic-weighted 7/10 (0) with the query's detections and 3/10 (1) without; semantic-fallback
// 7/10 (0).
TEST(LocalizationHeavyChanges, WeightedModesWithAndWithoutDetections) {
  const LocalizationSummary base = runMode(LocalizationMode::kBaseline);
  SCOPED_TRACE("baseline: " + base.toText());
  // Without the query's detections every correspondence of the query is unlabelled: the
  // weighted mode orders and scores by the map's labels only, and stays within one frame of
  // the baseline.
  const LocalizationSummary blind = runMode(LocalizationMode::kSemanticWeighted, false);
  SCOPED_TRACE("semantic-weighted without detections: " + blind.toText());
  EXPECT_LE(std::abs(blind.within_bounds - base.within_bounds), 1);
  // With them it beats the baseline, and the fallback (which also tries the baseline's
  // attempt) never does worse than the baseline.
  const LocalizationSummary weighted = runMode(LocalizationMode::kSemanticWeighted);
  SCOPED_TRACE("semantic-weighted: " + weighted.toText());
  EXPECT_GT(weighted.within_bounds, base.within_bounds);
  const LocalizationSummary fallback = runMode(LocalizationMode::kSemanticFallback);
  SCOPED_TRACE("semantic-fallback: " + fallback.toText());
  EXPECT_GE(fallback.within_bounds, base.within_bounds);
}

}  // namespace
}  // namespace semloc
