// The dynamic detector threshold's one definition, parser and rule (features/extractor.h).
#include <gtest/gtest.h>

#include "semloc/features/extractor.h"
#include "semloc/features/surf/dynamic_threshold.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

TEST(DynamicRange, ParsesOffAndMinMax) {
  int min = 7, max = 9;
  parseDynamicRange("off", min, max);
  EXPECT_EQ(min, 0);
  EXPECT_EQ(max, 0);
  parseDynamicRange("1000:5000", min, max);
  EXPECT_EQ(min, 1000);
  EXPECT_EQ(max, 5000);
  parseDynamicRange("300:300", min, max);
  EXPECT_EQ(min, 300);
  EXPECT_EQ(max, 300);
  EXPECT_EQ(dynamicRangeText(0, 0), "off");
  EXPECT_EQ(dynamicRangeText(1000, 5000), "1000:5000");
}

TEST(DynamicRange, RejectsWhatTheRuleDoesNotAllow) {
  for (const char* text : {"0:5000", "5000:1000", "-1:5", "1000", "", "a:b", "1:2:3", "0", "0:0"}) {
    int min = 1, max = 2;
    EXPECT_THROW(parseDynamicRange(text, min, max), OptionError) << text;
    EXPECT_EQ(min, 1) << text;  // untouched on error
    EXPECT_EQ(max, 2) << text;
  }
}

// ExtractorOptions::Check applies the same rule, and a dynamic threshold needs surf.
TEST(DynamicRange, CheckAppliesTheSameRule) {
  ExtractorOptions o = ExtractorOptions::surfDynamic();
  EXPECT_NO_THROW(o.Check());
  const surf::DynamicThresholdOptions d;
  EXPECT_EQ(o.dynamic_min, d.min_features);
  EXPECT_EQ(o.dynamic_max, d.max_features);
  o.dynamic_min = 0;  // MIN = 0 with MAX set was accepted once and turned the threshold on
  EXPECT_THROW(o.Check(), OptionError);
  o.dynamic_min = 6000;
  EXPECT_THROW(o.Check(), OptionError);
  o.dynamic_min = o.dynamic_max = 0;
  EXPECT_NO_THROW(o.Check());
  ExtractorOptions sift = ExtractorOptions::surfDynamic();
  sift.name = "sift";
  EXPECT_THROW(sift.Check(), OptionError);
  EXPECT_THROW(createExtractor(sift), OptionError);
  sift.dynamic_min = sift.dynamic_max = 0;
  EXPECT_NO_THROW(sift.Check());
  surf::DynamicThresholdOptions zero;
  zero.min_features = 0;
  EXPECT_THROW(zero.Check(), OptionError);
}

}  // namespace
}  // namespace semloc
