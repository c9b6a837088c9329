// estimateAbsolutePoseWeighted (issue 14): ordered sampling by trust, a weighted score, and
// movable objects as negative evidence.
#include <gtest/gtest.h>

#include <random>

#include "semloc/estimators/weighted_absolute_pose.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

struct Scene {
  Camera camera = Camera::astrobeeNavCam().scaled(640, 480).pinhole();
  Rigid3 T_cam_world = Rigid3::Identity();
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> points;
  WeightedCorrespondences trust;
};

Rigid3 randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  return makeRigid(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * u(rng), axis)),
                   Eigen::Vector3d(u(rng), u(rng), u(rng)));
}

// n points in front of the camera at T_cam_world, seen exactly, with the given trust.
void addInliers(Scene& s, const Rigid3& T_cam_world, int n, double weight, bool movable,
                std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Rigid3 T_world_cam = T_cam_world.inverse();
  for (int added = 0; added < n;) {
    const double depth = 2.0 + u(rng);
    const Eigen::Vector3d Xc(u(rng) * depth * 0.6, u(rng) * depth * 0.45, depth);
    const Eigen::Vector2d px = s.camera.project(Xc);
    if (px.x() < 0 || px.y() < 0 || px.x() > 639 || px.y() > 479) continue;
    s.points.push_back(T_world_cam * Xc);
    s.pixels.push_back(px);
    s.trust.weights.push_back(weight);
    s.trust.movable.push_back(movable);
    ++added;
  }
}

// n correspondences with random pixels (outliers of every pose).
void addOutliers(Scene& s, int n, double weight, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  addInliers(s, s.T_cam_world, n, weight, false, rng);
  for (size_t i = s.pixels.size() - n; i < s.pixels.size(); ++i)
    s.pixels[i] = {640 * u(rng), 480 * u(rng)};
}

double rotErr(const Rigid3& a, const Rigid3& b) { return rotationErrorDeg(a.linear(), b.linear()); }

TEST(WeightedAbsolutePose, EqualTrustIsThePlainEstimator) {
  std::mt19937 rng(5);
  Scene s;
  s.T_cam_world = randomPose(rng);
  addInliers(s, s.T_cam_world, 40, 0.5, false, rng);
  addOutliers(s, 60, 0.5, rng);
  AbsolutePoseOptions o;
  o.seed = 11;
  const AbsolutePoseResult plain = estimateAbsolutePose(s.pixels, s.points, s.camera, o);
  const WeightedPoseResult w =
      estimateAbsolutePoseWeighted(s.pixels, s.points, s.trust, s.camera, o, {});
  ASSERT_TRUE(plain.success);
  EXPECT_EQ(w.pose.num_inliers, plain.num_inliers);
  EXPECT_EQ(w.pose.inliers, plain.inliers);
  EXPECT_EQ(w.pose.iterations, plain.iterations);
  EXPECT_TRUE(w.pose.T_cam_world.isApprox(plain.T_cam_world, 0));
}

TEST(WeightedAbsolutePose, OrderedSamplingFindsAFewTrustedInliersAmongManyOutliers) {
  // 12 trusted inliers among 400 correspondences (3%): 100 uniform samples are all-inlier with
  // probability about 1e-4; sampling the trusted ones first finds the pose at once.
  std::mt19937 rng(7);
  Scene s;
  s.T_cam_world = randomPose(rng);
  addOutliers(s, 200, 0.1, rng);
  addInliers(s, s.T_cam_world, 12, 1.0, false, rng);
  addOutliers(s, 188, 0.1, rng);
  AbsolutePoseOptions o;
  o.max_iterations = 100;
  o.seed = 3;
  const AbsolutePoseResult plain = estimateAbsolutePose(s.pixels, s.points, s.camera, o);
  const WeightedPoseResult w =
      estimateAbsolutePoseWeighted(s.pixels, s.points, s.trust, s.camera, o, {});
  ASSERT_TRUE(w.pose.success);
  EXPECT_GE(w.pose.num_inliers, 12);
  // (an outlier or two that fall within 3 px of the true pose join the refinement)
  EXPECT_LT(rotErr(w.pose.T_cam_world, s.T_cam_world), 0.5);
  EXPECT_GE(w.score, 12.0);
  EXPECT_LT(plain.num_inliers, 12);  // the plain estimator did not find it in 100 samples
}

TEST(WeightedAbsolutePose, AMovedBagsConsensusIsRejectedAsNegativeEvidence) {
  // A bag moved since the survey: 40 consistent correspondences of a wrong camera pose, on a
  // movable object; 25 static ones of the true pose; 30 outliers. Every weight equal: the plain
  // estimator (and the weighted one without negative evidence) takes the bag's pose.
  std::mt19937 rng(9);
  Scene s;
  s.T_cam_world = randomPose(rng);
  Rigid3 T_bag = s.T_cam_world;
  T_bag.translation() += Eigen::Vector3d(0.4, -0.2, 0.1);
  addInliers(s, T_bag, 40, 1.0, true, rng);
  addInliers(s, s.T_cam_world, 25, 1.0, false, rng);
  addOutliers(s, 30, 1.0, rng);
  AbsolutePoseOptions o;
  o.seed = 1;
  const AbsolutePoseResult plain = estimateAbsolutePose(s.pixels, s.points, s.camera, o);
  ASSERT_TRUE(plain.success);
  EXPECT_GE(plain.num_inliers, 40);
  EXPECT_GT((plain.T_cam_world.translation() - s.T_cam_world.translation()).norm(), 0.3);

  const WeightedPoseResult off =
      estimateAbsolutePoseWeighted(s.pixels, s.points, s.trust, s.camera, o, {});
  EXPECT_GE(off.pose.num_inliers, 40);
  EXPECT_GT(off.movable_share, 0.9);

  const WeightedPoseResult on =
      estimateAbsolutePoseWeighted(s.pixels, s.points, s.trust, s.camera, o, {0.5});
  ASSERT_TRUE(on.pose.success);
  EXPECT_GE(on.pose.num_inliers, 25);
  EXPECT_LT(on.movable_share, 0.5);
  EXPECT_GT(on.rejected, 0);
  EXPECT_LT((on.pose.T_cam_world.translation() - s.T_cam_world.translation()).norm(), 1e-6);
}

TEST(WeightedAbsolutePose, BadInputs) {
  Scene s;
  std::mt19937 rng(1);
  addInliers(s, s.T_cam_world, 10, 1.0, false, rng);
  WeightedCorrespondences short_weights = s.trust;
  short_weights.weights.pop_back();
  EXPECT_THROW(estimateAbsolutePoseWeighted(s.pixels, s.points, short_weights, s.camera, {}, {}),
               OptionError);
  WeightedCorrespondences zero = s.trust;
  zero.weights[3] = 0;
  EXPECT_THROW(estimateAbsolutePoseWeighted(s.pixels, s.points, zero, s.camera, {}, {}),
               OptionError);
  EXPECT_THROW(estimateAbsolutePoseWeighted(s.pixels, s.points, s.trust, s.camera, {}, {0.0}),
               OptionError);
}

TEST(ProsacSchedule, GrowsFromTheTopFourToEveryCorrespondence) {
  const std::vector<int> t = prosacSchedule(100, 4, 1000);
  ASSERT_EQ(t.size(), 101u);
  EXPECT_EQ(t[4], 1);
  for (int n = 5; n <= 100; ++n) EXPECT_GT(t[n], t[n - 1]) << n;  // one set size per step
  EXPECT_LE(t[100], 1000 + 100);  // all of them within about the sample budget
  EXPECT_TRUE(prosacSchedule(3, 4, 1000) == std::vector<int>(4, 0));
}

}  // namespace
}  // namespace semloc
