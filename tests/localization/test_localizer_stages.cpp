// The relocalizer's stages one at a time, on hand-made inputs (no dataset): the mode strategy,
// the query mask and match sets, the class rule, the landmark index, aggregation and the pose.
#include <gtest/gtest.h>

#include <random>

#include "semloc/localization/landmark_index.h"
#include "semloc/localization/localization_mode.h"
#include "semloc/localization/map_matching.h"
#include "semloc/localization/query_features.h"
#include "semloc/localization/query_pose.h"
#include "semloc/matching/semantic_filter.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

// Default ISS classes: handrail 0, vent 1, light 2, hatch 3, dock 4, sign 5 static; cargo_bag 6,
// laptop 7 movable.
constexpr int kVent = 1, kLight = 2, kBag = 6;
const ClassMasks kClasses{ClassSet::defaultIss().staticMask(),
                          ClassSet::defaultIss().movableMask()};

LabelSet bit(int c) { return LabelSet::of(c); }

TEST(ModeStrategy, EachModeDecidedOnce) {
  const ModeStrategy b = modeStrategy(LocalizationMode::kBaseline);
  EXPECT_EQ(b.mask, ModeStrategy::Mask::kWholeImage);
  EXPECT_EQ(b.primary, ModeStrategy::Primary::kAll);
  EXPECT_FALSE(b.static_landmarks || b.fallback || b.non_movable_landmarks);
  EXPECT_TRUE(b.needsAllLandmarks());
  EXPECT_FALSE(b.needsStaticLandmarks());
  EXPECT_EQ(b.match_set, "all");

  const ModeStrategy s = modeStrategy(LocalizationMode::kSemantic);
  EXPECT_EQ(s.mask, ModeStrategy::Mask::kStaticBoxes);
  EXPECT_TRUE(s.static_landmarks);
  EXPECT_FALSE(s.fallback);
  EXPECT_FALSE(s.needsAllLandmarks());  // the semantic mode never reads the full index
  EXPECT_EQ(s.match_set, "semantic");

  // The weighted modes see the whole image, match static keypoints class by class and every
  // other keypoint against every landmark, movable ones included (issue 14).
  const ModeStrategy w = modeStrategy(LocalizationMode::kSemanticWeighted);
  EXPECT_EQ(w.mask, ModeStrategy::Mask::kWholeImage);
  EXPECT_EQ(w.primary, ModeStrategy::Primary::kStaticFirst);
  EXPECT_TRUE(w.static_landmarks && w.weighted && w.retrieve_weighted);
  EXPECT_FALSE(w.fallback || w.non_movable_landmarks);
  EXPECT_TRUE(w.needsAllLandmarks() && w.needsStaticLandmarks());
  EXPECT_EQ(w.match_set, "weighted");

  const ModeStrategy f = modeStrategy(LocalizationMode::kSemanticFallback);
  EXPECT_TRUE(f.static_landmarks && f.weighted && f.fallback);
  EXPECT_EQ(f.mask, ModeStrategy::Mask::kWholeImage);  // the baseline's features, for its attempt
  EXPECT_TRUE(f.needsAllLandmarks() && f.needsStaticLandmarks());
  EXPECT_FALSE(f.non_movable_landmarks);

  const ModeStrategy e = modeStrategy(LocalizationMode::kExcludeMovable);
  EXPECT_EQ(e.mask, ModeStrategy::Mask::kOutsideMovable);
  EXPECT_EQ(e.primary, ModeStrategy::Primary::kNotMovable);
  EXPECT_EQ(e.match_set, "non-movable");
  EXPECT_TRUE(e.non_movable_landmarks);

  for (const std::string& name : localizationModeNames())
    EXPECT_EQ(localizationModeName(localizationModeFromName(name)), name);
  EXPECT_THROW(localizationModeFromName("semantics"), OptionError);
}

TEST(QueryFeatures, MaskPerMode) {
  const std::vector<Detection> dets = {{kVent, 0.9f, cv::Rect2f(10, 10, 20, 20)},
                                       {kBag, 0.9f, cv::Rect2f(50, 10, 20, 20)}};
  const cv::Size size(100, 50);
  const cv::Point inside_vent(20, 20), inside_bag(60, 20), outside(90, 40);
  EXPECT_TRUE(queryMask(ModeStrategy::Mask::kWholeImage, dets, size, kClasses).empty());
  const cv::Mat st = queryMask(ModeStrategy::Mask::kStaticBoxes, dets, size, kClasses);
  EXPECT_EQ(st.at<uint8_t>(inside_vent), 255);
  EXPECT_EQ(st.at<uint8_t>(inside_bag), 0);
  EXPECT_EQ(st.at<uint8_t>(outside), 0);
  const cv::Mat ex = queryMask(ModeStrategy::Mask::kOutsideMovable, dets, size, kClasses);
  EXPECT_EQ(ex.at<uint8_t>(inside_vent), 255);
  EXPECT_EQ(ex.at<uint8_t>(inside_bag), 0);
  EXPECT_EQ(ex.at<uint8_t>(outside), 255);
}

TEST(QueryFeatures, MatchSetsPerRule) {
  QueryFeatures q;
  // 0 vent, 1 unlabelled, 2 bag, 3 vent and bag (overlapping boxes), 4 light.
  q.labels = {bit(kVent), 0, bit(kBag), bit(kVent) | bit(kBag), bit(kLight)};
  splitMatchSets(ModeStrategy::Primary::kAll, kClasses, q);
  EXPECT_EQ(q.primary, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(q.additions.empty());
  splitMatchSets(ModeStrategy::Primary::kNotMovable, kClasses, q);
  EXPECT_EQ(q.primary, (std::vector<int>{0, 1, 4}));
  EXPECT_TRUE(q.additions.empty());
  splitMatchSets(ModeStrategy::Primary::kStaticLabelled, kClasses, q);
  EXPECT_EQ(q.primary, (std::vector<int>{0, 3, 4}));
  EXPECT_EQ(q.additions, (std::vector<int>{1}));  // only unlabelled keypoints, never movable
  splitMatchSets(ModeStrategy::Primary::kStaticFirst, kClasses, q);
  EXPECT_EQ(q.primary, (std::vector<int>{0, 3, 4}));
  EXPECT_EQ(q.additions, (std::vector<int>{1, 2}));  // every other keypoint, movable included
}

TEST(ClassRule, LandmarkClassConsistent) {
  EXPECT_TRUE(landmarkClassConsistent(bit(kVent), kVent));
  EXPECT_TRUE(landmarkClassConsistent(bit(kVent) | bit(kBag), kVent));
  EXPECT_FALSE(landmarkClassConsistent(bit(kLight), kVent));
  EXPECT_FALSE(landmarkClassConsistent(0, kVent));
  EXPECT_FALSE(landmarkClassConsistent(bit(kVent), -1));  // unlabelled landmarks never pass
}

// A one-frame map: 200 keypoints with random descriptors; every other keypoint has a landmark,
// landmark i of class vent (even i), light, or none.
SparseMap oneFrameMap() {
  SparseMap map;
  map.camera = Camera::astrobeeNavCam().scaled(640, 480).pinhole();
  MapFrame f;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  f.descriptors = cv::Mat(200, 64, CV_32F);
  for (int k = 0; k < 200; ++k) {
    for (int j = 0; j < 64; ++j) f.descriptors.at<float>(k, j) = u(rng);
    f.keypoints.emplace_back(cv::Point2f(3.f * k, 100), 10.f);
    f.labels.push_back(0);
    if (k % 2) {
      f.landmark.push_back(-1);
      continue;
    }
    f.landmark.push_back(static_cast<int>(map.landmarks.size()));
    Landmark l;
    const int i = static_cast<int>(map.landmarks.size());
    l.class_id = i % 3 == 0 ? kVent : i % 3 == 1 ? kLight : -1;
    l.observations.push_back({0, k});
    map.landmarks.push_back(l);
  }
  map.frames.push_back(f);
  return map;
}

TEST(LandmarkIndex, MatchesLandmarkKeypointsOfTheFilteredClasses) {
  const SparseMap map = oneFrameMap();
  const MatcherOptions mo{.ratio = 0.8, .laplacian_sign = false};
  // The query: exact copies of every map keypoint's descriptor.
  const cv::Mat query = map.frames[0].descriptors.clone();
  const LandmarkIndex all(map, 0, std::nullopt, mo);
  const auto m_all = all.match(query);
  ASSERT_EQ(m_all.size(), 100u);  // the 100 keypoints with a landmark, each to itself
  for (const cv::DMatch& m : m_all) {
    EXPECT_EQ(m.queryIdx, m.trainIdx);
    EXPECT_GE(map.frames[0].landmark[m.trainIdx], 0);
  }
  const LandmarkIndex vents(map, 0, bit(kVent), mo);
  const auto m_vent = vents.match(query);
  ASSERT_EQ(m_vent.size(), 34u);  // landmarks 0, 3, ..., 99
  for (const cv::DMatch& m : m_vent) {
    EXPECT_EQ(m.queryIdx, m.trainIdx);
    EXPECT_EQ(map.landmarks[map.frames[0].landmark[m.trainIdx]].class_id, kVent);
  }
  // Excluding a class keeps the others and the unlabelled landmarks (exclude-movable's index).
  const LandmarkIndex no_lights(map, 0, std::nullopt, mo, bit(kLight));
  const auto m_no_lights = no_lights.match(query);
  ASSERT_EQ(m_no_lights.size(), 67u);  // 100 landmarks less the 33 lights (1, 4, ..., 97)
  for (const cv::DMatch& m : m_no_lights)
    EXPECT_NE(map.landmarks[map.frames[0].landmark[m.trainIdx]].class_id, kLight);
  EXPECT_TRUE(LandmarkIndex(map, 0, bit(kBag), mo).empty());
  EXPECT_TRUE(LandmarkIndex(map, 0, bit(kBag), mo).match(query).empty());
}

TEST(MapMatching, MatchToMapAppliesTheClassRule) {
  const SparseMap map = oneFrameMap();
  QueryFeatures q;
  q.features.descriptors = map.frames[0].descriptors.clone();
  q.features.keypoints = map.frames[0].keypoints;
  q.labels.assign(200, bit(kLight));  // every query keypoint inside a light box
  LocalizerOptions o;
  const MapMatchContext ctx{map, q, o, 0};
  std::vector<int> rows(200);
  for (int i = 0; i < 200; ++i) rows[i] = i;
  const LandmarkIndex all(map, 0, std::nullopt, o.matcher);
  const auto with_rule = matchToMap(ctx, makeQueryMatchSet(q, rows, true, o.matcher), all, {0, 0});
  ASSERT_EQ(with_rule.corrs.size(), 33u);  // only the light landmarks 1, 4, ..., 97
  for (const auto& c : with_rule.corrs) EXPECT_EQ(map.landmarks[c.landmark].class_id, kLight);
  const auto no_rule = matchToMap(ctx, makeQueryMatchSet(q, rows, false, o.matcher), all, {0, 0});
  EXPECT_EQ(no_rule.corrs.size(), 100u);
}

// The paper's interclass matching: the pooled ratio test (every static landmark) rejects a
// correct vent match because a light landmark looks almost the same; within the vent class the
// second neighbour is another vent, far away, and the match is kept.
TEST(MapMatching, PerClassRatioTestKeepsWhatThePooledOneRejects) {
  SparseMap map;
  map.camera = Camera::astrobeeNavCam().scaled(640, 480).pinhole();
  MapFrame f;
  f.descriptors = cv::Mat::zeros(3, 64, CV_32F);
  f.descriptors.at<float>(0, 0) = 1;  // vent landmark: the true match
  f.descriptors.at<float>(1, 0) = 1;  // light landmark, 0.1 away from the vent's descriptor
  f.descriptors.at<float>(1, 1) = 0.1f;
  f.descriptors.at<float>(2, 5) = 1;  // another vent, far away
  const int classes[3] = {kVent, kLight, kVent};
  for (int k = 0; k < 3; ++k) {
    f.keypoints.emplace_back(cv::Point2f(10.f * k, 10), 10.f);
    f.labels.push_back(bit(classes[k]));
    f.landmark.push_back(k);
    Landmark l;
    l.class_id = classes[k];
    l.observations.push_back({0, k});
    map.landmarks.push_back(l);
  }
  map.frames.push_back(f);
  QueryFeatures q;
  q.features.descriptors = cv::Mat::zeros(1, 64, CV_32F);
  q.features.descriptors.at<float>(0, 0) = 1;  // 0.1 from the vent, 0.141 from the light
  q.features.descriptors.at<float>(0, 2) = 0.1f;
  q.features.keypoints.emplace_back(cv::Point2f(0, 10), 10.f);
  q.labels = {bit(kVent)};
  LocalizerOptions o;
  const MapMatchContext ctx{map, q, o, 0};
  const LabelSet statik = ClassSet::defaultIss().staticMask();
  const LandmarkIndex pooled(map, 0, statik, o.matcher);
  EXPECT_TRUE(
      matchToMap(ctx, makeQueryMatchSet(q, {0}, true, o.matcher), pooled, {0, 0}).corrs.empty());
  const auto per_class_index = buildClassLandmarkIndexes(map, statik, o.matcher);
  ASSERT_EQ(per_class_index[0].class_ids, (std::vector<int>{kVent, kLight}));
  const QueryMatchSet set = makeQueryMatchSet(q, {0}, true, o.matcher, statik);
  ASSERT_EQ(set.class_ids, (std::vector<int>{kVent}));
  const CandidateMatches cm = matchToMapPerClass(ctx, set, per_class_index[0], {0, 0});
  ASSERT_EQ(cm.corrs.size(), 1u);
  EXPECT_EQ(cm.corrs[0].landmark, 0);
  EXPECT_EQ(cm.corrs[0].map_keypoint, 0);
}

TEST(MapMatching, AggregateTakesEachLandmarkAndKeypointOnce) {
  // Candidate B has more correspondences, so it goes first although retrieved second.
  CandidateMatches a{10, 0, {{0, 100, 10, 0}, {1, 101, 10, 1}}};
  CandidateMatches b{20, 1, {{2, 100, 20, 0}, {3, 102, 20, 1}, {4, 103, 20, 2}}};
  CandidateMatches c{30, 2, {{1, 104, 30, 0}, {5, 105, 30, 1}}};  // ties with a: a first
  std::vector<Correspondence2D3D> out;
  UsedKeys used;
  aggregateCorrespondences({a, b, c}, out, used);
  std::vector<std::pair<int, int>> got;
  for (const auto& x : out) got.emplace_back(x.query, x.landmark);
  // b: all three; a: landmark 100 taken, query 1 / landmark 101 kept; c: query 1 taken.
  EXPECT_EQ(got,
            (std::vector<std::pair<int, int>>{{2, 100}, {3, 102}, {4, 103}, {1, 101}, {5, 105}}));
  EXPECT_EQ(used.landmarks.size(), 5u);
}

TEST(QueryPose, EstimatePoseFromExactCorrespondences) {
  SparseMap map;
  map.camera = Camera::astrobeeNavCam().scaled(640, 480).pinhole();
  const Rigid3 T_world_cam = makeRigid(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
      Eigen::Vector3d(0.5, -0.2, 1.0));
  QueryFeatures q;
  std::vector<Correspondence2D3D> corrs;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d Xc(u(rng), 0.7 * u(rng), 2.5 + u(rng));
    const Eigen::Vector2d px = map.camera.project(Xc);
    Landmark l;
    l.position = T_world_cam * Xc;
    map.landmarks.push_back(l);
    q.features.keypoints.emplace_back(cv::Point2f(float(px.x()), float(px.y())), 5.f);
    corrs.push_back({i, i, 0, i});
  }
  LocalizerOptions o;
  const PoseEstimate p = estimatePose(map, q, corrs, o, 1);
  ASSERT_TRUE(p.success);
  EXPECT_EQ(p.matches, 40);
  EXPECT_EQ(p.inliers, 40);
  EXPECT_LT(p.rms_px, 0.01);
  EXPECT_LT((p.T_world_cam.translation() - T_world_cam.translation()).norm(), 1e-3);
  EXPECT_EQ(poseSupport(map, q, corrs, p.T_world_cam, 1.0), 40);
  EXPECT_EQ(poseSupport(map, q, corrs, Rigid3::Identity(), 1.0), 0);
  // Too few correspondences: no pose, identity, not a success.
  const std::vector<Correspondence2D3D> three(corrs.begin(), corrs.begin() + 3);
  const PoseEstimate none = estimatePose(map, q, three, o, 1);
  EXPECT_FALSE(none.success);
  EXPECT_EQ(none.inliers, 0);
  EXPECT_EQ(none.T_world_cam.matrix(), Rigid3::Identity().matrix());
}

}  // namespace
}  // namespace semloc
