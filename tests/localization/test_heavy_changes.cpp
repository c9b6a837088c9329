// "The benchmark bites" (issue 6): on a small synthetic scene with `--changes heavy`, the
// baseline relocalizer is confidently wrong on some frames (inliers >= the minimum, error beyond
// 0.3 m): the changes fool a plain relocalizer. A small dataset (iva_kibo_trans, the sequence
// where the baseline fails most, few frames) and a small map from the survey, made once.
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

LocalizationSummary runMode(LocalizationMode mode) {
  LocalizerOptions o;
  o.mode = mode;
  const Localizer loc(heavy().map, o);
  const auto& q = heavy().queries.front();
  return summarize(localizeSequence(loc, q, q.detections ? &*q.detections : nullptr, 2));
}

TEST(LocalizationHeavyChanges, BaselineIsConfidentlyWrongAndSemanticModesLessSo) {
  // With procedural wall textures the same scene does not fool the baseline (0 confidently
  // wrong of 10 when written): the look-alike walls need the real ISS textures (the default).
  ASSERT_TRUE(heavy().queries.front().detections.has_value());
  const LocalizationSummary base = runMode(LocalizationMode::kBaseline);
  SCOPED_TRACE("baseline: " + base.toText());
  ASSERT_EQ(base.with_groundtruth, kQueryFrames);
  // Frames the changed scene fools: localized with inliers >= the minimum, yet > 0.3 m off
  // (7 of 10 when written, mostly ~180 deg: the opposite wall's look-alike objects).
  EXPECT_GE(base.confidently_wrong, 4);
  // Every semantic mode is fooled less often (0-1 frames when written), and localizes at least
  // about half of the frames it did when written (issue 13): semantic 3, semantic-fallback 5,
  // exclude-movable 4 of 10 within the bounds. A mode that localizes nothing must fail here.
  const std::vector<std::pair<LocalizationMode, double>> min_success = {
      {LocalizationMode::kSemantic, 0.15},
      {LocalizationMode::kSemanticFallback, 0.25},
      {LocalizationMode::kExcludeMovable, 0.2}};
  for (const auto& [mode, min_rate] : min_success) {
    const LocalizationSummary s = runMode(mode);
    SCOPED_TRACE(localizationModeName(mode) + ": " + s.toText());
    EXPECT_LT(s.confidently_wrong, base.confidently_wrong);
    EXPECT_GE(s.success_rate, min_rate);
  }
}

}  // namespace
}  // namespace semloc
