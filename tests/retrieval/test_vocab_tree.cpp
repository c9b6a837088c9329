#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "semloc/map/map_file.h"
#include "semloc/map/sparse_map.h"
#include "semloc/retrieval/vocab_tree.h"
#include "semloc/util/atomic_file.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

// Synthetic "images": frame i draws descriptors around the cluster centres [8 i, 8 i + 24) of a
// shared pool, so neighbouring frames share structure as neighbouring keyframes do.
struct SyntheticDescriptors {
  DescriptorType type;
  int frames = 40, per_frame = 150, dims;
  std::vector<cv::Mat> centres;  // one row each

  SyntheticDescriptors(DescriptorType t, uint32_t seed)
      : type(t), dims(t == DescriptorType::kFloat ? 64 : 32) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.f, 1.f);
    const int pool = 8 * frames + 24;
    for (int c = 0; c < pool; ++c) {
      if (type == DescriptorType::kFloat) {
        cv::Mat m(1, dims, CV_32F);
        for (int j = 0; j < dims; ++j) m.at<float>(0, j) = n(rng);
        centres.push_back(m);
      } else {
        cv::Mat m(1, dims, CV_8U);
        for (int j = 0; j < dims; ++j) m.at<uint8_t>(0, j) = static_cast<uint8_t>(rng());
        centres.push_back(m);
      }
    }
  }

  cv::Mat draw(int frame, uint32_t seed) const {
    std::mt19937 rng(seed * 7919u + static_cast<uint32_t>(frame));
    std::normal_distribution<float> n(0.f, 0.15f);
    std::uniform_int_distribution<int> pick(8 * frame, 8 * frame + 23);
    std::bernoulli_distribution flip(0.04);
    cv::Mat d(per_frame, dims, type == DescriptorType::kFloat ? CV_32F : CV_8U);
    for (int r = 0; r < per_frame; ++r) {
      const cv::Mat& c = centres[pick(rng)];
      for (int j = 0; j < dims; ++j) {
        if (type == DescriptorType::kFloat) {
          d.at<float>(r, j) = c.at<float>(0, j) + n(rng);
        } else {
          uint8_t b = c.at<uint8_t>(0, j);
          for (int k = 0; k < 8; ++k)
            if (flip(rng)) b = static_cast<uint8_t>(b ^ (1u << k));
          d.at<uint8_t>(r, j) = b;
        }
      }
    }
    return d;
  }
};

class VocabTreeTest : public ::testing::TestWithParam<DescriptorType> {};

TEST_P(VocabTreeTest, QueryRanksTheSameFrameFirst) {
  const SyntheticDescriptors s(GetParam(), 3);
  std::vector<cv::Mat> images;
  for (int i = 0; i < s.frames; ++i) images.push_back(s.draw(i, 1));
  VocabularyOptions o;
  o.depth = 3;
  const VocabularyTree tree = VocabularyTree::train(images, GetParam(), o);
  EXPECT_GT(tree.numWords(), 100);
  EXPECT_LE(tree.numWords(), 1000);
  RetrievalDatabase db(tree.numWords());
  for (const auto& im : images) db.add(tree.transform(im));
  int first = 0, top3 = 0;
  for (int i = 0; i < s.frames; ++i) {
    const BowVector q = tree.transform(s.draw(i, 2));  // new draws of the same frame
    EXPECT_NEAR(std::accumulate(q.values.begin(), q.values.end(), 0.0), 1.0, 1e-5);
    const auto r = db.query(q, 5);
    ASSERT_FALSE(r.empty());
    first += r[0].frame == i;
    for (size_t k = 0; k < std::min<size_t>(3, r.size()); ++k) top3 += r[k].frame == i;
    for (size_t k = 1; k < r.size(); ++k) EXPECT_GE(r[k - 1].score, r[k].score);
    // The inverted index and a linear scan agree exactly.
    const auto lin = db.queryLinear(q, 5);
    ASSERT_EQ(lin.size(), r.size());
    for (size_t k = 0; k < r.size(); ++k) {
      EXPECT_EQ(lin[k].frame, r[k].frame);
      EXPECT_DOUBLE_EQ(lin[k].score, r[k].score);
    }
  }
  EXPECT_GE(first, 0.9 * s.frames);
  EXPECT_GE(top3, 0.97 * s.frames);
  // A vector scores 1 with itself.
  EXPECT_NEAR(l1Score(db.vectors()[0], db.vectors()[0]), 1.0, 1e-5);
}

// Weighted term frequencies (the weighted relocalization modes' retrieval, issue 14): equal
// weights give the unweighted vector, a zero weight drops the row, and a row's weight shifts
// its word's share.
TEST_P(VocabTreeTest, WeightedTransform) {
  const SyntheticDescriptors s(GetParam(), 3);
  std::vector<cv::Mat> images;
  for (int i = 0; i < s.frames; ++i) images.push_back(s.draw(i, 1));
  VocabularyOptions o;
  o.depth = 3;
  const VocabularyTree tree = VocabularyTree::train(images, GetParam(), o);
  const cv::Mat q = s.draw(4, 2);
  const BowVector plain = tree.transform(q);
  const BowVector equal = tree.transform(q, std::vector<float>(q.rows, 0.3f));
  ASSERT_EQ(equal.words, plain.words);
  for (size_t i = 0; i < plain.size(); ++i) EXPECT_NEAR(equal.values[i], plain.values[i], 1e-6);
  // Zero weight on the second half = the first half alone.
  std::vector<float> half(q.rows, 1.0f);
  for (int r = q.rows / 2; r < q.rows; ++r) half[r] = 0;
  const BowVector first = tree.transform(q.rowRange(0, q.rows / 2));
  const BowVector dropped = tree.transform(q, half);
  ASSERT_EQ(dropped.words, first.words);
  for (size_t i = 0; i < first.size(); ++i) EXPECT_NEAR(dropped.values[i], first.values[i], 1e-6);
  EXPECT_TRUE(tree.transform(q, std::vector<float>(q.rows, 0.0f)).empty());
  EXPECT_THROW(tree.transform(q, std::vector<float>(3, 1.0f)), OptionError);
  std::vector<float> negative(q.rows, 1.0f);
  negative[0] = -1;
  EXPECT_THROW(tree.transform(q, negative), OptionError);
}

TEST_P(VocabTreeTest, TrainingIsSeededAndStoredExactly) {
  const SyntheticDescriptors s(GetParam(), 5);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 10; ++i) images.push_back(s.draw(i, 1));
  VocabularyOptions o;
  o.depth = 2;
  o.seed = 11;
  const VocabularyTree a = VocabularyTree::train(images, GetParam(), o);
  const VocabularyTree b = VocabularyTree::train(images, GetParam(), o);
  EXPECT_TRUE(a == b);
  test::TempDir tmp;
  saveVocabulary(tmp / "v.vocab", a);
  const VocabularyTree c = loadVocabulary(tmp / "v.vocab");
  EXPECT_TRUE(a == c);
  EXPECT_EQ(a.transform(images[3]), c.transform(images[3]));
  // Corrupt vocabulary files fail cleanly.
  const std::string bytes = readFile(tmp / "v.vocab");
  for (int i = 0; i < 40; ++i) {
    std::string x = bytes;
    const size_t pos = (static_cast<size_t>(i) * 104729u + 5u) % x.size();
    x[pos] = static_cast<char>(x[pos] ^ 0x10);
    writeFileAtomic(tmp / "bad.vocab", x);
    EXPECT_THROW(loadVocabulary(tmp / "bad.vocab"), InputError) << pos;
  }
  writeFileAtomic(tmp / "short.vocab", bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(loadVocabulary(tmp / "short.vocab"), InputError);
  // A map file is not a vocabulary.
  EXPECT_THROW(parseMap(bytes, "v.vocab"), InputError);
}

TEST_P(VocabTreeTest, RejectsMismatchedDescriptors) {
  const SyntheticDescriptors s(GetParam(), 5);
  std::vector<cv::Mat> images{s.draw(0, 1), s.draw(1, 1)};
  VocabularyOptions o;
  o.depth = 2;
  const VocabularyTree t = VocabularyTree::train(images, GetParam(), o);
  const cv::Mat other = GetParam() == DescriptorType::kFloat
                            ? cv::Mat(3, 32, CV_8U, cv::Scalar(1))
                            : cv::Mat(3, 64, CV_32F, cv::Scalar(1));
  EXPECT_THROW(t.transform(other), InputError);
  EXPECT_THROW(VocabularyTree::train({}, GetParam(), o), InputError);
}

INSTANTIATE_TEST_SUITE_P(FloatAndBinary, VocabTreeTest,
                         ::testing::Values(DescriptorType::kFloat, DescriptorType::kBinary),
                         [](const auto& p) {
                           return p.param == DescriptorType::kFloat ? std::string("Float")
                                                                    : std::string("Binary");
                         });

TEST(VocabularyOptions, Check) {
  VocabularyOptions o;
  EXPECT_NO_THROW(o.Check());
  EXPECT_EQ(o.branching, 10);
  EXPECT_EQ(o.depth, 4);
  o.branching = 1;
  EXPECT_THROW(o.Check(), OptionError);
  o.branching = 10;
  o.depth = 0;
  EXPECT_THROW(o.Check(), OptionError);
}

TEST(RetrievalDatabase, RejectsBadVectors) {
  RetrievalDatabase db(10);
  EXPECT_THROW(db.add({{3, 12}, {0.5f, 0.5f}}), InputError);  // word out of range
  EXPECT_THROW(db.add({{5, 3}, {0.5f, 0.5f}}), InputError);   // not increasing
  EXPECT_EQ(db.add({{1, 3}, {0.5f, 0.5f}}), 0);
  EXPECT_TRUE(db.query({{7}, {1.f}}, 3).empty());
  EXPECT_EQ(db.query({{3}, {1.f}}, 3).at(0).frame, 0);
}

}  // namespace
}  // namespace semloc
