#include <gtest/gtest.h>

#include "semloc/evaluation/detection_metrics.h"

namespace semloc {
namespace {

DetectionSet gtSet() {
  DetectionSet gt;  // default ISS classes: handrail 0, vent 1, ...
  gt.images["a.png"] = {{1, 1.f, {0, 0, 10, 10}}, {1, 1.f, {50, 50, 10, 10}}};
  gt.images["b.png"] = {{0, 1.f, {0, 0, 20, 5}}};
  return gt;
}

TEST(DetectionMetrics, PerfectDetectionsGiveOne) {
  const DetectionSet gt = gtSet();
  const DetectionEvaluation ev = evaluateDetections(gt, gt);
  EXPECT_DOUBLE_EQ(ev.map, 1.0);
  EXPECT_DOUBLE_EQ(ev.precision, 1.0);
  EXPECT_DOUBLE_EQ(ev.recall, 1.0);
  EXPECT_EQ(ev.iou_histogram.back(), 3);
  ASSERT_EQ(ev.classes.size(), 2u);  // handrail and vent have boxes
}

TEST(DetectionMetrics, ApPrecisionRecallAndHistogram) {
  const DetectionSet gt = gtSet();
  DetectionSet est;
  // vent: a correct box (0.9), a false one (0.8), the second box found late (0.6, IoU 0.68);
  // handrail: missed; a duplicate of the first vent box (0.3) is a false positive.
  est.images["gray/a.png"] = {{1, 0.9f, {0, 0, 10, 10}},
                              {1, 0.8f, {200, 200, 10, 10}},
                              {1, 0.6f, {51, 51, 10, 10}},
                              {1, 0.3f, {0, 0, 10, 9}}};
  est.images["c.png"] = {{1, 0.9f, {0, 0, 10, 10}}};  // no ground truth: ignored
  const DetectionEvaluation ev = evaluateDetections(est, gt, {.iou = 0.5, .score = 0.5f});
  ASSERT_EQ(ev.classes.size(), 2u);
  EXPECT_EQ(ev.classes[0].name, "handrail");
  EXPECT_DOUBLE_EQ(ev.classes[0].ap, 0.0);
  // vent: precision 1 at recall 0.5, 2/3 at recall 1 -> AP = 0.5 * 1 + 0.5 * 2/3.
  EXPECT_NEAR(ev.classes[1].ap, 0.5 + 0.5 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(ev.map, (0.5 + 0.5 * 2.0 / 3.0) / 2, 1e-12);
  EXPECT_EQ(ev.tp, 2);
  EXPECT_EQ(ev.fp, 1);
  EXPECT_EQ(ev.fn, 1);
  EXPECT_EQ(ev.ignored_images, 1);
  EXPECT_NEAR(ev.precision, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(ev.recall, 2.0 / 3.0, 1e-12);
  // Best IoUs at the operating score: 1.0, 81 / 119 = 0.68, 0 (the missed handrail).
  int total = 0;
  for (int n : ev.iou_histogram) total += n;
  EXPECT_EQ(total, 3);
  EXPECT_EQ(ev.iou_histogram[0], 1);
  EXPECT_EQ(ev.iou_histogram[6], 1);
  EXPECT_EQ(ev.iou_histogram[9], 1);
}

}  // namespace
}  // namespace semloc
