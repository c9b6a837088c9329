#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "semloc/io/calibration.h"
#include "semloc/io/hugin_pto.h"
#include "semloc/io/image.h"
#include "semloc/pipeline/two_view.h"
#include "support/hugin_pair.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

// Real ISS pair: SIFT baseline matches inside the convex hull of the hand-checked Hugin control
// points agree with the homography fitted to them.
TEST(TwoViewReal, SiftBaselineMatchesAgreeWithHuginHomography) {
  SEMLOC_REQUIRE_SHARED();
  const test::HuginPair pair = test::loadHuginPair();
  ASSERT_EQ(pair.project.images.size(), 2u);
  ASSERT_GE(pair.project.control_points.size(), 10u);
  ASSERT_FALSE(pair.H.empty());
  TwoViewOptions o;
  o.mode = TwoViewMode::kBaseline;
  o.extractor.name = "sift";
  const TwoViewResult r = runTwoView(pair.a, pair.b, ClassSet::defaultIss(), o);
  ASSERT_GT(r.matches.size(), 100u);

  const auto [inside, agree] = pair.agreement(r);
  ASSERT_GT(inside, 50);
  const double share = static_cast<double>(agree) / inside;
  RecordProperty("agree_share", std::to_string(share));
  EXPECT_GE(share, 0.80) << agree << " / " << inside;
  // The five-point estimate keeps most of the matches.
  EXPECT_TRUE(r.pose.success);
  EXPECT_GT(r.pose.num_inliers, static_cast<int>(0.6 * r.matches.size()));
}

// The same pair with hand-made boxes: pre never matches across classes; post keeps a subset of
// the baseline matches, all class-consistent.
TEST(TwoViewReal, SemanticModesOnRealImages) {
  SEMLOC_REQUIRE_SHARED();
  TwoViewImage a, b;
  a.gray = loadGray(test::issReal("m0000182.jpg"));
  b.gray = loadGray(test::issReal("m0000210.jpg"));
  a.camera = b.camera = assumedCamera(a.gray.size());
  // Boxes roughly over the same wall regions in both (the second view is shifted ~50 px down).
  a.detections = {{1, 0.9f, cv::Rect2f(50, 50, 300, 250)},
                  {2, 0.9f, cv::Rect2f(350, 250, 350, 300)}};
  b.detections = {{1, 0.9f, cv::Rect2f(50, 100, 300, 250)},
                  {2, 0.9f, cv::Rect2f(350, 300, 350, 300)}};
  const ClassSet classes = ClassSet::defaultIss();
  TwoViewOptions o;
  o.mode = TwoViewMode::kBaseline;
  const auto base = runTwoView(a, b, classes, o);
  o.mode = TwoViewMode::kPost;
  const auto post = runTwoView(a, b, classes, o);
  o.mode = TwoViewMode::kPre;
  const auto pre = runTwoView(a, b, classes, o);
  EXPECT_LT(post.matches.size(), base.matches.size());
  EXPECT_GT(post.matches.size(), 20u);
  EXPECT_GT(pre.matches.size(), 20u);
  for (const auto& m : post.matches)
    EXPECT_TRUE(classConsistent(post.labels0[m.queryIdx], post.labels1[m.trainIdx]));
  for (const auto& m : pre.matches)
    EXPECT_TRUE(classConsistent(pre.labels0[m.queryIdx], pre.labels1[m.trainIdx]));
  // pre detects only inside boxes.
  for (size_t i = 0; i < pre.features0.size(); ++i) EXPECT_NE(pre.labels0[i], 0u);
  EXPECT_LT(pre.features0.size(), base.features0.size());
}

}  // namespace
}  // namespace semloc
