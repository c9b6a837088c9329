// The pre mode's class passes: budgets, and one labelled detection pass per class.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "semloc/pipeline/class_passes.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

constexpr int kVent = 1, kLight = 2, kBag = 6;

TEST(ClassPasses, BudgetsByAreaAndFixed) {
  const ExtractorOptions dyn = ExtractorOptions::surfDynamic();  // 1000:5000
  const PassBudget quarter = classPassBudget(dyn, PrePasses::kPerClassArea, 0.25, 1024);
  EXPECT_EQ(quarter.dynamic_min, 250);
  EXPECT_EQ(quarter.dynamic_max, 1250);
  EXPECT_EQ(quarter.cap, 1250);
  const PassBudget fixed = classPassBudget(dyn, PrePasses::kPerClassFixed, 0.25, 1024);
  EXPECT_EQ(fixed.dynamic_max, 1024);
  EXPECT_EQ(fixed.dynamic_min, 205);  // the extractor's 1:5 proportion
  EXPECT_EQ(fixed.cap, 1024);
  // A tiny share still gets one feature.
  EXPECT_EQ(classPassBudget(dyn, PrePasses::kPerClassArea, 1e-6, 1024).dynamic_max, 1);
  ExtractorOptions sift;
  sift.max_features = 2000;
  EXPECT_EQ(classPassBudget(sift, PrePasses::kPerClassArea, 0.5, 1024).cap, 1000);
  EXPECT_EQ(classPassBudget(sift, PrePasses::kPerClassArea, 0.5, 1024).dynamic_max, 0);
  EXPECT_EQ(classPassBudget(ExtractorOptions{}, PrePasses::kPerClassArea, 0.5, 1024).cap, 0);
  EXPECT_EQ(prePassesFromName(prePassesName(PrePasses::kPerClassFixed)), PrePasses::kPerClassFixed);
  EXPECT_THROW(prePassesFromName("per-box"), OptionError);
}

cv::Mat texture() {
  cv::Mat img(240, 320, CV_8U);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  return img;
}

TEST(ClassPasses, OnePassPerClassEachKeypointInItsClassBoxes) {
  const cv::Mat img = texture();
  // Two vents and a light (static), a bag (movable, not in `classes`).
  const std::vector<Detection> dets = {{kVent, 0.9f, cv::Rect2f(10, 10, 80, 80)},
                                       {kVent, 0.9f, cv::Rect2f(200, 20, 60, 60)},
                                       {kLight, 0.9f, cv::Rect2f(60, 120, 150, 100)},
                                       {kBag, 0.9f, cv::Rect2f(230, 140, 80, 80)}};
  const LabelSet classes = LabelSet::of(kVent) | LabelSet::of(kLight);
  ExtractorOptions sift;
  sift.max_features = 300;
  for (PrePasses p : {PrePasses::kPerClassArea, PrePasses::kPerClassFixed}) {
    SCOPED_TRACE(prePassesName(p));
    std::vector<LabelSet> labels;
    const Features f = extractPerClass(img, dets, classes, sift, p, 50, labels);
    ASSERT_EQ(labels.size(), f.size());
    ASSERT_EQ(f.descriptors.rows, static_cast<int>(f.size()));
    int vents = 0, lights = 0;
    for (size_t i = 0; i < f.size(); ++i) {
      const cv::Point2f pt = f.keypoints[i].pt;
      ASSERT_TRUE(labels[i] == (LabelSet::of(kVent)) || labels[i] == (LabelSet::of(kLight)));
      const int c = labels[i] == (LabelSet::of(kVent)) ? kVent : kLight;
      (c == kVent ? vents : lights)++;
      bool inside = false;
      for (const Detection& d : dets) inside = inside || (d.class_id == c && d.box.contains(pt));
      EXPECT_TRUE(inside) << pt;
    }
    // Passes in class id order: the vents' keypoints first.
    EXPECT_GT(vents, 0);
    EXPECT_GT(lights, 0);
    for (int i = 0; i < vents; ++i) EXPECT_EQ(labels[i], LabelSet::of(kVent));
    if (p == PrePasses::kPerClassFixed) {
      EXPECT_LE(vents, 50);
      EXPECT_LE(lights, 50);
    } else {
      // Areas 6400 + 3600 (vents) and 15000 (light): caps 300 * 0.4 and 300 * 0.6.
      EXPECT_LE(vents, 120);
      EXPECT_LE(lights, 180);
    }
  }
  // No box of the classes: no features, the extractor's descriptor type.
  std::vector<LabelSet> labels;
  const Features none =
      extractPerClass(img, {dets[3]}, classes, sift, PrePasses::kPerClassArea, 50, labels);
  EXPECT_EQ(none.size(), 0u);
  EXPECT_TRUE(labels.empty());
}

}  // namespace
}  // namespace semloc
