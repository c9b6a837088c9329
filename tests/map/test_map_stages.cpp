#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "semloc/map/image_pairs.h"
#include "semloc/map/keyframes.h"
#include "semloc/map/landmark_labels.h"
#include "semloc/map/tracks.h"

namespace semloc {
namespace {

LabelSet bit(int c) { return LabelSet::of(c); }

// Frames with the given label sets, one keypoint per label set.
std::vector<MapFrame> labelledFrames(const std::vector<std::vector<LabelSet>>& labels) {
  std::vector<MapFrame> frames(labels.size());
  for (size_t f = 0; f < labels.size(); ++f) {
    frames[f].labels = labels[f];
    frames[f].keypoints.resize(labels[f].size());
    frames[f].landmark.assign(labels[f].size(), -1);
  }
  return frames;
}

TEST(LandmarkLabels, TheMajorityClassWinsWithItsShare) {
  // Class 3 in three of four observations (one also in class 5), one unlabelled.
  const auto frames = labelledFrames({{bit(3)}, {bit(3) | bit(5)}, {bit(3)}, {0}});
  const ClassVote v = voteLandmarkClass({{0, 0}, {1, 0}, {2, 0}, {3, 0}}, frames);
  EXPECT_EQ(v.class_id, 3);
  EXPECT_FLOAT_EQ(v.vote_share, 0.75f);
}

TEST(LandmarkLabels, TiesGoToTheSmallestClassAndAClassBeatsNone) {
  const auto frames = labelledFrames({{bit(6)}, {bit(2)}, {0}, {0}, {bit(6) | bit(2)}});
  // Classes 2 and 6 with two votes each: the smaller id wins.
  EXPECT_EQ(voteLandmarkClass({{0, 0}, {1, 0}, {4, 0}}, frames).class_id, 2);
  // One vote for class 6, one for none: the class wins.
  EXPECT_EQ(voteLandmarkClass({{0, 0}, {2, 0}}, frames).class_id, 6);
  // More unlabelled observations than any class: none.
  const ClassVote none = voteLandmarkClass({{0, 0}, {2, 0}, {3, 0}}, frames);
  EXPECT_EQ(none.class_id, -1);
  EXPECT_FLOAT_EQ(none.vote_share, 2.0f / 3.0f);
}

TEST(LandmarkLabels, LabelAndLinkEveryLandmark) {
  auto frames = labelledFrames({{0, bit(1)}, {bit(1), bit(4)}, {bit(4)}});
  std::vector<Landmark> landmarks(2);
  landmarks[0].observations = {{0, 1}, {1, 0}};
  landmarks[1].observations = {{1, 1}, {2, 0}};
  labelLandmarks(frames, landmarks);
  EXPECT_EQ(landmarks[0].class_id, 1);
  EXPECT_EQ(landmarks[1].class_id, 4);
  EXPECT_FLOAT_EQ(landmarks[1].vote_share, 1.0f);
  linkLandmarks(frames, landmarks);
  EXPECT_EQ(frames[0].landmark, (std::vector<int>{-1, 0}));
  EXPECT_EQ(frames[1].landmark, (std::vector<int>{0, 1}));
  EXPECT_EQ(frames[2].landmark, (std::vector<int>{1}));
}

PairMatches pairMatches(int a, int b, std::vector<std::pair<int, int>> query_train) {
  PairMatches p;
  p.a = a;
  p.b = b;
  for (const auto& [q, t] : query_train) p.verified.emplace_back(q, t, 0.f);
  p.raw = p.verified.size();
  return p;
}

TEST(Tracks, ComponentsOfTheMatchGraphSortedByFrame) {
  // Frames of 3, 2 and 2 keypoints (frame:keypoint):
  //   0:0 - 1:1 - 2:0  a track over three frames, joined through frame 1;
  //   0:2 - 2:1        a two-frame track; 0:1 and 1:0 unmatched.
  const std::vector<size_t> sizes{3, 2, 2};
  const std::vector<PairMatches> matches{pairMatches(0, 1, {{0, 1}}), pairMatches(1, 2, {{1, 0}}),
                                         pairMatches(0, 2, {{2, 1}})};
  const TrackSet t = buildTracks(sizes, matches, 2);
  EXPECT_EQ(t.all, 2u);
  EXPECT_EQ(t.inconsistent, 0u);
  EXPECT_EQ(t.too_short, 0u);
  ASSERT_EQ(t.tracks.size(), 2u);
  EXPECT_EQ(t.tracks[0], (Track{{0, 0}, {1, 1}, {2, 0}}));
  EXPECT_EQ(t.tracks[1], (Track{{0, 2}, {2, 1}}));
}

TEST(Tracks, InconsistentAndShortTracksAreDropped) {
  const std::vector<size_t> sizes{2, 2, 1};
  // 0:0 and 0:1 both reach 1:0: two keypoints of frame 0 in one component.
  // 1:1 - 2:0: a two-observation track, short for a minimum of 3.
  const std::vector<PairMatches> matches{pairMatches(0, 1, {{0, 0}, {1, 0}}),
                                         pairMatches(1, 2, {{1, 0}})};
  const TrackSet t = buildTracks(sizes, matches, 3);
  EXPECT_EQ(t.all, 2u);
  EXPECT_EQ(t.inconsistent, 1u);
  EXPECT_EQ(t.too_short, 1u);
  EXPECT_TRUE(t.tracks.empty());
  // With a minimum of 2 the short one is kept.
  const TrackSet t2 = buildTracks(sizes, matches, 2);
  ASSERT_EQ(t2.tracks.size(), 1u);
  EXPECT_EQ(t2.tracks[0], (Track{{1, 1}, {2, 0}}));
}

Rigid3 poseAt(double x, double yaw_deg) {
  return makeRigid(
      Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d(x, 0, 0));
}

TEST(Keyframes, ByBaselineOrRotationFromTheLastKeyframe) {
  const std::vector<Rigid3> poses{poseAt(0, 0),    poseAt(0.05, 0),  poseAt(0.12, 0),
                                  poseAt(0.13, 0), poseAt(0.13, 20), poseAt(0.14, 21)};
  // Both thresholds 0: every pose.
  EXPECT_EQ(selectKeyframes(poses, 0, 0).image, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  // 10 cm: poses 0 and 2 (12 cm from 0); 3..5 are within 10 cm of 2.
  const Keyframes by_baseline = selectKeyframes(poses, 0.1, 0);
  EXPECT_EQ(by_baseline.image, (std::vector<int>{0, 2}));
  ASSERT_EQ(by_baseline.T_world_cam.size(), 2u);
  EXPECT_TRUE(by_baseline.T_world_cam[1].isApprox(poses[2]));
  // Or 10 degrees: also pose 4 (20 degrees from 2).
  EXPECT_EQ(selectKeyframes(poses, 0.1, 10).image, (std::vector<int>{0, 2, 4}));
}

TEST(ImagePairs, TemporalNeighboursWithoutRetrieval) {
  const ImagePairs p = selectPairs(RetrievalDatabase{}, 4, 2, 0);
  EXPECT_EQ(p.temporal, 5);
  EXPECT_EQ(p.pairs, (std::vector<std::pair<int, int>>{{0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}}));
}

}  // namespace
}  // namespace semloc
