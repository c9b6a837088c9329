// demo --detections: the names, their files, the option checks and the side-by-side tables.
#include <gtest/gtest.h>

#include <cmath>

#include "semloc/pipeline/demo.h"
#include "semloc/pipeline/demo_detections.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

TEST(DemoDetections, NamesFilesAndChecks) {
  for (const auto& n : demoDetectionsNames())
    EXPECT_EQ(demoDetectionsName(demoDetectionsFromName(n)), n);
  EXPECT_THROW(demoDetectionsFromName("yolo"), OptionError);
  EXPECT_EQ(demoDetectionsFile(DemoDetections::kSimulated), "detections.json");
  EXPECT_EQ(demoDetectionsFile(DemoDetections::kGroundTruth), "detections_gt.json");
  EXPECT_EQ(demoDetectionsFile(DemoDetections::kLearned), "detections_learned.json");
  DemoOptions o;
  EXPECT_EQ(o.detections, "simulated");
  EXPECT_NO_THROW(o.Check());
  o.detector = "m.onnx";  // a detector without learned detections
  EXPECT_THROW(o.Check(), OptionError);
  o.detections = "learned";
  EXPECT_NO_THROW(o.Check());
  o.detections = "best";
  EXPECT_THROW(o.Check(), OptionError);
}

TEST(DemoDetections, ComparisonTablePairsColumnsByLabelAndRow) {
  Table a, b;
  a.title = b.title = "success rate";
  a.columns = {"baseline", "semantic"};
  a.addRow("td_yaw", {0.5, 0.25});
  a.addRow("td_roll", {0.75, 1.0});
  b.columns = {"semantic", "baseline"};  // another order, a row missing
  b.addRow("td_yaw", {0.125, 0.5});
  const Table t = detectionsComparisonTable(a, b, "learned");
  EXPECT_EQ(t.title, "success rate: simulated and learned detections");
  ASSERT_EQ(t.columns.size(), 4u);
  EXPECT_EQ(t.columnLabel(0), "baseline: simulated");
  EXPECT_EQ(t.columnLabel(3), "semantic: learned");
  EXPECT_DOUBLE_EQ(t.cells[0][1].value, 0.5);    // td_yaw baseline, learned
  EXPECT_DOUBLE_EQ(t.cells[0][3].value, 0.125);  // td_yaw semantic, learned
  EXPECT_DOUBLE_EQ(t.cells[1][2].value, 1.0);    // td_roll semantic, simulated
  EXPECT_TRUE(std::isnan(t.cells[1][3].value));  // td_roll absent from the learned pass
  Table other = b;
  other.title = "APE (m)";
  EXPECT_EQ(detectionsComparisonTables({a}, {other, b}, "gt").size(), 1u);
}

}  // namespace
}  // namespace semloc
