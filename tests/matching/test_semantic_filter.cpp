#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "semloc/matching/matcher.h"
#include "semloc/matching/semantic_filter.h"

namespace semloc {
namespace {

// Hand-made features: descriptors are one-hot-ish vectors so that nearest neighbours are known.
Features makeFeatures(const std::vector<cv::Point2f>& pts, const cv::Mat& desc) {
  Features f;
  for (const auto& p : pts) f.keypoints.emplace_back(p, 5.f);
  f.descriptors = desc;
  f.norm = cv::NORM_L2;
  return f;
}

cv::Mat randomDescriptors(int n, int dims, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g;
  cv::Mat d(n, dims, CV_32F);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < dims; ++j) d.at<float>(i, j) = g(rng);
    cv::normalize(d.row(i), d.row(i));
  }
  return d;
}

TEST(SemanticFilter, PostKeepsExactlyTheClassConsistentPairs) {
  const std::vector<LabelSet> l0 = {0b001, 0b010, 0b011, 0, 0b100};
  const std::vector<LabelSet> l1 = {0b001, 0b001, 0b010, 0b010, 0b100, 0};
  std::vector<cv::DMatch> all;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 6; ++j) all.emplace_back(i, j, 0.f);
  const auto kept = filterClassConsistent(all, l0, l1);
  size_t expected = 0;
  for (const auto& m : all) expected += (l0[m.queryIdx] & l1[m.trainIdx]) != 0;
  ASSERT_EQ(kept.size(), expected);
  for (const auto& m : kept) EXPECT_NE(l0[m.queryIdx] & l1[m.trainIdx], 0u);
  // An unlabelled keypoint never passes.
  for (const auto& m : kept) {
    EXPECT_NE(m.queryIdx, 3);
    EXPECT_NE(m.trainIdx, 5);
  }
}

TEST(SemanticFilter, PreNeverMatchesAcrossClasses) {
  // Image 1 holds exact copies of image 0's descriptors, but with the classes permuted for
  // half of them: the true nearest neighbour is then in another class and must not be taken.
  const int n = 200;
  const cv::Mat d0 = randomDescriptors(n, 64, 1);
  std::vector<cv::Point2f> pts(n, {10, 10});
  std::vector<LabelSet> l0(n), l1(n);
  for (int i = 0; i < n; ++i) {
    l0[i] = LabelSet::of(i % 4);
    l1[i] = i % 2 ? l0[i] : LabelSet::of((i % 4 + 1) % 4);
  }
  const Features f0 = makeFeatures(pts, d0), f1 = makeFeatures(pts, d0.clone());
  const auto m = matchWithinClasses(f0, l0, f1, l1, 0b1111, MatcherOptions{});
  ASSERT_FALSE(m.empty());
  int identity = 0;
  for (const auto& x : m) {
    EXPECT_TRUE(classConsistent(l0[x.queryIdx], l1[x.trainIdx]))
        << x.queryIdx << " -> " << x.trainIdx;
    identity += x.queryIdx == x.trainIdx;
  }
  // Every same-class copy is found (distance 0 passes any ratio test).
  EXPECT_EQ(identity, n / 2);
  // A plain match of everything finds all identities, half of them across classes.
  const auto plain = matchDescriptors(f0.descriptors, f1.descriptors, cv::NORM_L2, {});
  EXPECT_EQ(plain.size(), static_cast<size_t>(n));
}

TEST(Matcher, RatioTestAndMutualCheckAndDeterminism) {
  const cv::Mat d0 = randomDescriptors(500, 64, 2);
  cv::Mat d1 = d0.clone();
  cv::Mat noise = randomDescriptors(500, 64, 3) * 0.05;
  d1 += noise;
  MatcherOptions o;
  o.seed = 7;
  const auto a = matchDescriptors(d0, d1, cv::NORM_L2, o);
  // OpenCV's global generator state must not leak into the kd-trees.
  for (int i = 0; i < 1000; ++i) cv::theRNG().next();
  std::srand(12345);
  const auto b = matchDescriptors(d0, d1, cv::NORM_L2, o);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].queryIdx, b[i].queryIdx);
    EXPECT_EQ(a[i].trainIdx, b[i].trainIdx);
    EXPECT_EQ(a[i].distance, b[i].distance);
  }
  int right = 0;
  for (const auto& m : a) right += m.queryIdx == m.trainIdx;
  EXPECT_GT(right, 480);
  // Duplicated train rows: every neighbour pair is ambiguous, the ratio test rejects all.
  cv::Mat dup;
  cv::vconcat(d1, d1, dup);
  EXPECT_TRUE(matchDescriptors(d0, dup, cv::NORM_L2, o).empty());
  o.mutual = true;
  EXPECT_LE(matchDescriptors(d0, d1, cv::NORM_L2, o).size(), a.size());
}

TEST(Matcher, BinaryDescriptorsUseHamming) {
  std::mt19937 rng(4);
  cv::Mat d0(100, 32, CV_8U);
  for (int i = 0; i < d0.rows; ++i)
    for (int j = 0; j < d0.cols; ++j) d0.at<uchar>(i, j) = static_cast<uchar>(rng());
  cv::Mat d1 = d0.clone();
  for (int i = 0; i < d1.rows; ++i) d1.at<uchar>(i, 0) ^= 1;  // one bit flipped
  const auto m = matchDescriptors(d0, d1, cv::NORM_HAMMING, {});
  ASSERT_EQ(m.size(), 100u);
  for (const auto& x : m) {
    EXPECT_EQ(x.queryIdx, x.trainIdx);
    EXPECT_FLOAT_EQ(x.distance, 1.f);
  }
}

}  // namespace
}  // namespace semloc
