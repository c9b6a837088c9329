// The semantic prior of 2D-3D correspondences and the weighted pose (issue 14), on hand-made
// inputs: what each kind of correspondence weighs, and a moved bag whose consistent matches
// outnumber the static ones.
#include <gtest/gtest.h>

#include <random>

#include "semloc/localization/query_pose.h"
#include "semloc/localization/semantic_prior.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

// Default ISS classes: vent 1, light 2 static; cargo_bag 6 movable.
constexpr int kVent = 1, kLight = 2, kBag = 6;
const ClassMasks kClasses{ClassSet::defaultIss().staticMask(),
                          ClassSet::defaultIss().movableMask()};
LabelSet bit(int c) { return LabelSet::of(c); }

TEST(SemanticPrior, KindOfEachCorrespondence) {
  EXPECT_EQ(matchSemantics(bit(kVent), kVent, kClasses), MatchSemantics::kStaticSameClass);
  EXPECT_EQ(matchSemantics(bit(kVent) | bit(kBag), kVent, kClasses),
            MatchSemantics::kStaticSameClass);  // a vent seen through a bag's box
  EXPECT_EQ(matchSemantics(bit(kVent), kLight, kClasses), MatchSemantics::kInconsistent);
  EXPECT_EQ(matchSemantics(bit(kBag), kVent, kClasses), MatchSemantics::kMovable);
  EXPECT_EQ(matchSemantics(LabelSet{}, kBag, kClasses), MatchSemantics::kMovable);
  EXPECT_EQ(matchSemantics(LabelSet{}, kVent, kClasses), MatchSemantics::kUnlabelled);
  EXPECT_EQ(matchSemantics(bit(kVent), -1, kClasses), MatchSemantics::kUnlabelled);
  EXPECT_EQ(matchSemantics(LabelSet{}, -1, kClasses), MatchSemantics::kUnlabelled);
}

TEST(SemanticPrior, WeightsAndChecks) {
  SemanticPriorOptions o;
  EXPECT_NO_THROW(o.Check());
  EXPECT_GT(o.weight(MatchSemantics::kStaticSameClass), o.weight(MatchSemantics::kUnlabelled));
  EXPECT_GT(o.weight(MatchSemantics::kUnlabelled), o.weight(MatchSemantics::kMovable));
  EXPECT_GT(o.weight(MatchSemantics::kUnlabelled), o.weight(MatchSemantics::kInconsistent));
  o.movable_weight = 0;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.max_movable_share = 1.5;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.retrieval_movable_weight = -0.1;
  EXPECT_THROW(o.Check(), OptionError);
}

// A map of landmarks and a query that sees them: `n` landmarks of class `cls` seen from the
// camera pose T_cam_world_seen, put in the map where they were at survey time (T_cam_world_map:
// a moved object is seen at one pose and mapped at another).
struct BagScene {
  SparseMap map;
  QueryFeatures query;
  std::vector<Correspondence2D3D> corrs;
  Rigid3 T_cam_world = Rigid3::Identity();

  void add(int n, int cls, const LabelSet& query_labels, const Rigid3& T_cam_world_map,
           std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    for (int added = 0; added < n;) {
      const double depth = 2.0 + u(rng);
      const Eigen::Vector3d Xc(u(rng) * depth * 0.6, u(rng) * depth * 0.45, depth);
      const Eigen::Vector2d px = map.camera.project(Xc);
      if (px.x() < 0 || px.y() < 0 || px.x() > 639 || px.y() > 479) continue;
      Landmark l;
      l.position = T_cam_world_map.inverse() * Xc;
      l.class_id = cls;
      corrs.push_back({static_cast<int>(query.features.keypoints.size()),
                       static_cast<int>(map.landmarks.size()), 0, 0});
      map.landmarks.push_back(l);
      query.features.keypoints.emplace_back(cv::Point2f(px.x(), px.y()), 10.f);
      query.labels.push_back(query_labels);
      ++added;
    }
  }
};

TEST(SemanticPrior, AMovedBagsLargestConsensusIsRejected) {
  // The bag was 0.4 m elsewhere at survey time: its 40 matches agree on a wrong camera pose.
  // 25 vents agree on the true one. The baseline's RANSAC takes the bag's pose; with movable
  // objects as negative evidence the weighted estimate rejects it and finds the true pose.
  std::mt19937 rng(4);
  BagScene s;
  s.map.camera = Camera::astrobeeNavCam().scaled(640, 480).pinhole();
  s.map.classes = ClassSet::defaultIss();
  Rigid3 bag_moved = s.T_cam_world;
  bag_moved.translation() += Eigen::Vector3d(0.4, 0.1, 0.0);
  s.add(40, kBag, bit(kBag), bag_moved, rng);
  s.add(25, kVent, bit(kVent), s.T_cam_world, rng);

  LocalizerOptions o;
  const PoseEstimate base = estimatePose(s.map, s.query, s.corrs, o, 1);
  ASSERT_TRUE(base.success);
  EXPECT_GE(base.inliers, 40);
  EXPECT_GT(base.T_world_cam.translation().norm(), 0.3);  // the bag's pose, confidently wrong
  EXPECT_GT(movableSupportShare(s.map, s.query, s.corrs, kClasses, base.T_world_cam, 3.0), 0.9);

  // Equal weights, so that only the negative evidence decides.
  o.prior.static_weight = o.prior.movable_weight = 1.0;
  const PoseEstimate off = estimatePoseWeighted(s.map, s.query, s.corrs, kClasses, o, 1);
  EXPECT_GE(off.inliers, 40);
  o.prior.max_movable_share = 0.5;
  const PoseEstimate on = estimatePoseWeighted(s.map, s.query, s.corrs, kClasses, o, 1);
  ASSERT_TRUE(on.success);
  EXPECT_EQ(on.inliers, 25);
  EXPECT_LT(on.T_world_cam.translation().norm(), 1e-6);

  // The default weights alone (movable 0.1) prefer the vents' pose too.
  LocalizerOptions weighted;
  const PoseEstimate w = estimatePoseWeighted(s.map, s.query, s.corrs, kClasses, weighted, 1);
  ASSERT_TRUE(w.success);
  EXPECT_LT(w.T_world_cam.translation().norm(), 1e-6);
}

}  // namespace
}  // namespace semloc
