// frames.csv: the inline detector's time per frame (ms_detection) is a column only when a
// detector ran.
#include <gtest/gtest.h>

#include <string>

#include "semloc/localization/sequence_localizer.h"

namespace semloc {
namespace {

SequenceLocalization twoFrames() {
  SequenceLocalization s;
  for (int i = 0; i < 2; ++i) {
    FrameLocalization f;
    f.timestamp_ns = 100 + i;
    f.key = "gray/" + std::to_string(100 + i) + ".png";
    s.frames.push_back(f);
  }
  return s;
}

std::string line(const std::string& csv, int n) {
  size_t b = 0;
  for (int i = 0; i < n; ++i) b = csv.find('\n', b) + 1;
  return csv.substr(b, csv.find('\n', b) - b);
}

TEST(FramesCsv, DetectionColumnOnlyWithInlineDetection) {
  SequenceLocalization s = twoFrames();
  EXPECT_FALSE(s.hasDetectionTimes());
  EXPECT_EQ(s.framesCsv().find("ms_detection"), std::string::npos);

  s.setDetectionTimes({{"gray/101.png", 12.5}, {"gray/999.png", 3.0}});
  EXPECT_TRUE(s.hasDetectionTimes());
  EXPECT_LT(s.frames[0].ms_detection, 0);
  EXPECT_DOUBLE_EQ(s.frames[1].ms_detection, 12.5);
  const std::string csv = s.framesCsv();
  EXPECT_NE(line(csv, 0).find(",ms_total,ms_detection"), std::string::npos) << csv;
  EXPECT_EQ(line(csv, 1).back(), ',') << csv;  // no time for the first frame: blank
  EXPECT_NE(line(csv, 2).find(",12.500"), std::string::npos) << csv;
  // The reproducible form has no timings at all.
  EXPECT_EQ(s.framesCsv(false).find(",ms_"), std::string::npos);
}

}  // namespace
}  // namespace semloc
