// Five-point RANSAC with ordered sampling and a weighted score (estimators/weighted_relative_pose).
#include <gtest/gtest.h>

#include <vector>

#include "semloc/estimators/weighted_relative_pose.h"
#include "semloc/evaluation/two_view_metrics.h"
#include "semloc/geometry/pose.h"
#include "semloc/util/error.h"
#include "semloc/util/random.h"

namespace semloc {
namespace {

double uniform(Random& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng.next() >> 11) * 0x1.0p-53;
}

// n points at 2-6 m in front of camera 0, seen by camera 1 after the motion T_c1_c0.
void addPoints(const Rigid3& T_c1_c0, int n, Random& rng, std::vector<Eigen::Vector2d>& x0,
               std::vector<Eigen::Vector2d>& x1) {
  for (int added = 0; added < n;) {
    const double depth = uniform(rng, 2, 6);
    const Eigen::Vector3d X0(uniform(rng, -0.8, 0.8) * depth, uniform(rng, -0.6, 0.6) * depth,
                             depth);
    const Eigen::Vector3d X1 = T_c1_c0 * X0;
    if (X1.z() < 0.5) continue;
    x0.push_back(X0.hnormalized());
    x1.push_back(X1.hnormalized());
    ++added;
  }
}

Rigid3 motion(double yaw, const Eigen::Vector3d& t) {
  return makeRigid(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY())), t);
}

// The camera moves (the static scene) while a bag moves with it: the bag's points follow another
// motion and outnumber the static ones, so the largest consensus is the bag's.
struct MovedBag {
  Rigid3 camera = motion(0.15, Eigen::Vector3d(0.4, 0.05, 0.1));
  Rigid3 bag = motion(-0.05, Eigen::Vector3d(-0.3, 0.2, 0.0));
  std::vector<Eigen::Vector2d> x0, x1;
  std::vector<double> weights;  // static 1.0, the bag's 0.1
  int n_static = 0;
};

MovedBag movedBag(uint64_t seed) {
  MovedBag s;
  Random rng(seed);
  addPoints(s.camera, 60, rng, s.x0, s.x1);
  s.n_static = 60;
  addPoints(s.bag, 140, rng, s.x0, s.x1);
  s.weights.assign(60, 1.0);
  s.weights.resize(200, 0.1);
  return s;
}

TEST(WeightedRelativePose, TrustedStaticMatchesWinOverALargerMovingConsensus) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const MovedBag s = movedBag(seed);
    RelativePoseOptions o;
    o.seed = seed;
    const RelativePoseResult plain = estimateRelativePose(s.x0, s.x1, 500.0, o);
    const RelativePoseResult weighted =
        estimateRelativePoseWeighted(s.x0, s.x1, s.weights, 500.0, o);
    ASSERT_TRUE(plain.success && weighted.success) << seed;
    // Unweighted RANSAC takes the bag's motion (140 of 200); the weighted score the camera's.
    EXPECT_GT(relativePoseErrors(plain.R, plain.t, s.camera).rotation_deg, 2.0) << seed;
    const auto e = relativePoseErrors(weighted.R, weighted.t, s.camera);
    // A few of the bag's points fall within 1 px of the camera's epipolar lines and join the
    // refinement: close to the true motion, not exact.
    EXPECT_LT(e.rotation_deg, 0.2) << seed;
    EXPECT_LT(e.heading_deg, 1.5) << seed;
    int static_inliers = 0;
    for (int i = 0; i < s.n_static; ++i) static_inliers += weighted.inliers[i];
    EXPECT_EQ(static_inliers, s.n_static) << seed;
  }
}

TEST(WeightedRelativePose, EqualWeightsAreTheUnweightedEstimate) {
  const MovedBag s = movedBag(9);
  const RelativePoseOptions o;
  const RelativePoseResult plain = estimateRelativePose(s.x0, s.x1, 500.0, o);
  const RelativePoseResult same =
      estimateRelativePoseWeighted(s.x0, s.x1, std::vector<double>(s.x0.size(), 0.5), 500.0, o);
  ASSERT_TRUE(plain.success);
  EXPECT_EQ(same.inliers, plain.inliers);
  EXPECT_TRUE(same.R.isApprox(plain.R, 0));
  EXPECT_TRUE(same.t.isApprox(plain.t, 0));
}

TEST(WeightedRelativePose, SameSeedSameResultAndNoisyInliersStillFound) {
  MovedBag s = movedBag(3);
  Random rng(77);
  for (size_t i = 0; i < s.x0.size(); ++i)  // about 0.5 px noise at f = 500
    s.x1[i] += Eigen::Vector2d(uniform(rng, -1e-3, 1e-3), uniform(rng, -1e-3, 1e-3));
  RelativePoseOptions o;
  o.seed = 4;
  const RelativePoseResult a = estimateRelativePoseWeighted(s.x0, s.x1, s.weights, 500.0, o);
  const RelativePoseResult b = estimateRelativePoseWeighted(s.x0, s.x1, s.weights, 500.0, o);
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_TRUE(a.R.isApprox(b.R, 0));
  EXPECT_LT(relativePoseErrors(a.R, a.t, s.camera).rotation_deg, 0.5);
  EXPECT_GE(a.num_inliers, 50);
}

TEST(WeightedRelativePose, BadInputIsAnErrorAndTooFewMatchesNoEstimate) {
  const MovedBag s = movedBag(1);
  const RelativePoseOptions o;
  EXPECT_THROW(estimateRelativePoseWeighted(s.x0, s.x1, {1.0}, 500.0, o), OptionError);
  std::vector<double> w = s.weights;
  w[3] = 0;
  EXPECT_THROW(estimateRelativePoseWeighted(s.x0, s.x1, w, 500.0, o), OptionError);
  const std::vector<Eigen::Vector2d> few0(s.x0.begin(), s.x0.begin() + 4);
  const std::vector<Eigen::Vector2d> few1(s.x1.begin(), s.x1.begin() + 4);
  const RelativePoseResult r =
      estimateRelativePoseWeighted(few0, few1, {1.0, 0.5, 0.5, 0.1}, 500.0, o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.inliers.size(), 4u);
}

}  // namespace
}  // namespace semloc
