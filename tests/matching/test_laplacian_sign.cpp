// The Laplacian sign in matching (issue 3): SURF keypoints of opposite signs are never matched,
// and the per-frame matcher (one index built once) gives what matchDescriptors gives.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "semloc/io/calibration.h"
#include "semloc/io/hugin_pto.h"
#include "semloc/io/image.h"
#include "semloc/matching/matcher.h"
#include "semloc/pipeline/two_view.h"
#include "semloc/util/error.h"
#include "support/hugin_pair.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

cv::Mat randomRows(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, 1);
  cv::Mat d(rows, cols, CV_32F);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) d.at<float>(i, j) = n(rng);
  return d;
}

void expectSame(const std::vector<cv::DMatch>& a, const std::vector<cv::DMatch>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].queryIdx, b[i].queryIdx);
    EXPECT_EQ(a[i].trainIdx, b[i].trainIdx);
    EXPECT_EQ(a[i].distance, b[i].distance);
  }
}

TEST(FrameMatcher, GivesTheMatchesOfMatchDescriptors) {
  const cv::Mat d0 = randomRows(400, 64, 1);
  const cv::Mat d1 = d0 + randomRows(400, 64, 2) * 0.3;
  for (bool mutual : {false, true}) {
    MatcherOptions o;
    o.seed = 3;
    o.mutual = mutual;
    const FrameMatcher train(d1, cv::NORM_L2, o), back(d0, cv::NORM_L2, o);
    const auto expected = matchDescriptors(d0, d1, cv::NORM_L2, o);
    ASSERT_GT(expected.size(), 100u);
    expectSame(train.match(d0, {}, &back), expected);
  }
  // Mutual matching without the query's matcher is refused.
  MatcherOptions m;
  m.mutual = true;
  EXPECT_THROW(FrameMatcher(d1, cv::NORM_L2, m).match(d0), OptionError);
}

TEST(FrameMatcher, SignedMatchingNeverPairsOppositeSigns) {
  // Each d1 row is a noisy copy of the d0 row, and half of the copies have the opposite sign:
  // those must stay unmatched (or find a same-sign row), never their opposite-sign twin.
  const int n = 300;
  const cv::Mat d0 = randomRows(n, 64, 4);
  const cv::Mat d1 = d0 + randomRows(n, 64, 5) * 0.05;
  std::vector<int8_t> s0(n), s1(n);
  for (int i = 0; i < n; ++i) {
    s0[i] = i % 3 == 0 ? -1 : 1;
    s1[i] = i % 2 == 0 ? s0[i] : static_cast<int8_t>(-s0[i]);
  }
  MatcherOptions o;
  const auto plain = matchDescriptors(d0, d1, cv::NORM_L2, o);
  int opposite_plain = 0;
  for (const auto& m : plain) opposite_plain += s0[m.queryIdx] != s1[m.trainIdx];
  EXPECT_GT(opposite_plain, n / 4);  // without signs, the twins are found whatever their sign
  const auto signed_matches = matchDescriptors(d0, s0, d1, s1, cv::NORM_L2, o);
  int twins = 0;
  for (const auto& m : signed_matches) {
    EXPECT_EQ(s0[m.queryIdx], s1[m.trainIdx]);
    twins += m.queryIdx == m.trainIdx;
  }
  EXPECT_GE(twins, n / 2 - 5);  // the same-sign twins are still found
  for (size_t i = 1; i < signed_matches.size(); ++i)
    EXPECT_LT(signed_matches[i - 1].queryIdx, signed_matches[i].queryIdx);
  // The option off, or signs on one side only: plain matching.
  o.laplacian_sign = false;
  expectSame(matchDescriptors(d0, s0, d1, s1, cv::NORM_L2, o), plain);
  o.laplacian_sign = true;
  expectSame(matchDescriptors(d0, s0, d1, {}, cv::NORM_L2, o), plain);
  // Mutual within the sign classes.
  o.mutual = true;
  for (const auto& m : matchDescriptors(d0, s0, d1, s1, cv::NORM_L2, o))
    EXPECT_EQ(s0[m.queryIdx], s1[m.trainIdx]);
  // Binary descriptors too.
  cv::Mat b0(n, 32, CV_8U), b1;
  cv::randu(b0, 0, 256);
  b1 = b0.clone();
  o.mutual = false;
  for (const auto& m : matchDescriptors(b0, s0, b1, s1, cv::NORM_HAMMING, o))
    EXPECT_EQ(s0[m.queryIdx], s1[m.trainIdx]);
}

TEST(FrameMatcher, SignsOnlyForSurf) {
  std::vector<cv::KeyPoint> kps(3);
  kps[0].class_id = 1;
  kps[1].class_id = -1;
  kps[2].class_id = -1;
  EXPECT_EQ(laplacianSigns(kps, "surf"), (std::vector<int8_t>{1, -1, -1}));
  EXPECT_TRUE(laplacianSigns(kps, "sift").empty());
  EXPECT_TRUE(laplacianSigns(kps, "akaze").empty());
}

// The real ISS pair with SURF: no match of opposite Laplacian signs, and the matches inside the
// convex hull of the Hugin control points agree with their homography (>= 85%).
TEST(TwoViewReal, SurfMatchesKeepTheLaplacianSignAndAgreeWithHugin) {
  SEMLOC_REQUIRE_SHARED();
  const test::HuginPair pair = test::loadHuginPair();
  ASSERT_FALSE(pair.H.empty());
  const TwoViewImage& a = pair.a;
  const TwoViewImage& b = pair.b;
  TwoViewOptions o;
  o.mode = TwoViewMode::kBaseline;
  o.extractor.name = "surf";
  o.matcher.ratio = 0.7;
  auto agreement = [&](const TwoViewResult& r, int* inside, int* opposite) {
    *opposite = 0;
    for (const auto& m : r.matches)
      *opposite += (r.features0.keypoints[m.queryIdx].class_id < 0) !=
                   (r.features1.keypoints[m.trainIdx].class_id < 0);
    const auto g = pair.agreement(r);
    *inside = g.inside;
    return g.share();
  };
  int inside = 0, opposite = 0;
  const TwoViewResult r = runTwoView(a, b, ClassSet::defaultIss(), o);
  const double share = agreement(r, &inside, &opposite);
  o.matcher.laplacian_sign = false;
  int inside_plain = 0, opposite_plain = 0;
  const double share_plain =
      agreement(runTwoView(a, b, ClassSet::defaultIss(), o), &inside_plain, &opposite_plain);
  std::printf(
      "[laplacian sign] with: %zu matches, %d inside the hull, %.1f%% agree; without: %d inside, "
      "%.1f%% agree, %d of opposite sign\n",
      r.matches.size(), inside, 100 * share, inside_plain, 100 * share_plain, opposite_plain);
  EXPECT_EQ(opposite, 0);
  ASSERT_GT(inside, 50);
  EXPECT_GE(share, 0.85);
  EXPECT_GE(inside, inside_plain * 9 / 10);  // the sign costs no more than a few good matches
}

}  // namespace
}  // namespace semloc
