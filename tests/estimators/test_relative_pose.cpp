#include <gtest/gtest.h>

#include <random>

#include "semloc/estimators/relative_pose.h"
#include "semloc/evaluation/two_view_metrics.h"
#include "semloc/geometry/epipolar.h"
#include "semloc/geometry/pose.h"
#include "support/random_two_view.h"

namespace semloc {
namespace {

using Scene = test::RandomTwoView;

TEST(RelativePose, ExactCorrespondences) {
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    const Scene s = test::randomTwoView(100, seed);
    const auto r = estimateRelativePose(s.x0, s.x1, 500.0, {});
    ASSERT_TRUE(r.success) << seed;
    const auto e = relativePoseErrors(r.R, r.t, s.T_c1_c0);
    EXPECT_LT(e.rotation_deg, 1e-6) << seed;
    EXPECT_LT(e.heading_deg, 1e-6) << seed;
    EXPECT_EQ(r.num_inliers, 100);
  }
}

TEST(RelativePose, HalfOutliersAndOnePixelNoise) {
  const double f = 600.0;
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    Scene s = test::randomTwoView(400, seed);
    std::mt19937 rng(seed + 100);
    std::normal_distribution<double> noise(0, 1.0 / f);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (size_t i = 0; i < s.x0.size(); ++i) {
      s.x0[i] += Eigen::Vector2d(noise(rng), noise(rng));
      s.x1[i] += Eigen::Vector2d(noise(rng), noise(rng));
      if (i % 2) s.x1[i] = 2.0 * Eigen::Vector2d(u(rng), u(rng));  // 50% outliers
    }
    const auto r = estimateRelativePose(s.x0, s.x1, f, {});
    ASSERT_TRUE(r.success) << seed;
    const auto e = relativePoseErrors(r.R, r.t, s.T_c1_c0);
    EXPECT_LT(e.rotation_deg, 0.5) << seed;
    EXPECT_LT(e.heading_deg, 5.0) << seed;
  }
}

TEST(RelativePose, TooFewMatchesGivesNoEstimate) {
  const Scene s = test::randomTwoView(4, 1);
  EXPECT_FALSE(estimateRelativePose(s.x0, s.x1, 500.0, {}).success);
}

TEST(CorrectMatches, KnownPixelErrorsGiveExpectedCounts) {
  // Perturb x1 perpendicular to its epipolar line by known pixel distances d; the squared
  // symmetric epipolar distance is then about (d/f)^2 * 2 in normalised units for small
  // rotations, so with f = 30 px per unit: d = 0.1 px -> ~2.2e-5 (correct), d = 1 px -> 2.2e-3
  // (wrong).
  Scene s = test::randomTwoView(100, 5);
  const Eigen::Matrix3d E = essentialFromPose(s.T_c1_c0.linear(), s.T_c1_c0.translation());
  int expected = 0;
  for (size_t i = 0; i < s.x1.size(); ++i) {
    const Eigen::Vector3d line = E * s.x0[i].homogeneous();
    const Eigen::Vector2d n = line.head<2>().normalized();
    const double shift = i % 3 == 0 ? 0.05 : 0.005;  // normalised units
    s.x1[i] += n * shift;
    expected += symmetricEpipolarSq(E.normalized(), s.x0[i], s.x1[i]) < 5e-4;
  }
  const Camera cam = Camera::astrobeeNavCam().pinhole();
  const auto c = correctMatches(s.x0, s.x1, cam, s.T_c1_c0);
  EXPECT_FALSE(c.rotation_only);
  EXPECT_EQ(c.num_correct, expected);
  // The shifts were chosen so that all small ones pass and all large ones fail.
  EXPECT_EQ(c.num_correct, 100 - 34);
  for (size_t i = 0; i < s.x1.size(); ++i) EXPECT_EQ(c.correct[i] != 0, i % 3 != 0) << i;
}

TEST(CorrectMatches, EpipolarDistanceIsScaleInvariantAndZeroOnExactMatches) {
  const Scene s = test::randomTwoView(20, 6);
  const Eigen::Matrix3d E = essentialFromPose(s.T_c1_c0.linear(), s.T_c1_c0.translation());
  for (size_t i = 0; i < s.x0.size(); ++i) {
    EXPECT_LT(symmetricEpipolarSq(E, s.x0[i], s.x1[i]), 1e-20);
    const Eigen::Vector2d off = s.x1[i] + Eigen::Vector2d(0.01, -0.02);
    EXPECT_NEAR(symmetricEpipolarSq(E, s.x0[i], off), symmetricEpipolarSq(7.0 * E, s.x0[i], off),
                1e-15);
  }
}

TEST(CorrectMatches, RotationOnlyPairsUseTransferError) {
  const Camera cam = Camera::astrobeeNavCam().pinhole();
  const Rigid3 T = makeRigid(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY())),
                             Eigen::Vector3d(0.001, 0, 0));
  std::vector<Eigen::Vector2d> x0, x1;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d X(0.1 * i - 0.5, 0.05 * i, 1.0);
    x0.push_back(X.hnormalized());
    Eigen::Vector2d p = (T.linear() * X).hnormalized();
    if (i >= 6) p.x() += 3.0 / cam.fx;  // 3 px off: wrong
    if (i < 3) p.x() += 1.0 / cam.fx;   // 1 px off: still correct
    x1.push_back(p);
  }
  const auto c = correctMatches(x0, x1, cam, T);
  EXPECT_TRUE(c.rotation_only);
  EXPECT_EQ(c.num_correct, 6);
}

}  // namespace
}  // namespace semloc

namespace semloc {
namespace {

TEST(RelativePose, PureRotationFallsBackToRotationOnlyModel) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> noise(0, 0.3 / 600);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.15, Eigen::Vector3d(0.2, 1, 0.1).normalized()).matrix();
  std::vector<Eigen::Vector2d> x0, x1;
  for (int i = 0; i < 300; ++i) {
    const double depth = 4 + 2 * u(rng);
    const Eigen::Vector3d X(u(rng) * depth, u(rng) * depth, depth);
    x0.push_back(X.hnormalized() + Eigen::Vector2d(noise(rng), noise(rng)));
    x1.push_back((R * X).hnormalized() + Eigen::Vector2d(noise(rng), noise(rng)));
    if (i % 4 == 0) x1.back() = Eigen::Vector2d(u(rng), u(rng));
  }
  const auto r = estimateRelativePose(x0, x1, 600.0, {});
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(r.rotation_only);
  EXPECT_LT(rotationErrorDeg(r.R, R), 0.1);
  EXPECT_GT(r.num_inliers, 200);
  // With a real baseline the fallback stays out of the way.
  const Scene s = test::randomTwoView(100, 3);
  EXPECT_FALSE(estimateRelativePose(s.x0, s.x1, 500.0, {}).rotation_only);
}

}  // namespace
}  // namespace semloc
