#include <gtest/gtest.h>

#include <random>

#include "semloc/estimators/absolute_pose.h"

namespace semloc {
namespace {

struct Problem {
  Camera camera;
  Rigid3 T_cam_world;
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> points;
};

// Points on and in front of an ISS-like wall seen by the (FOV-distorted) nav_cam.
Problem makeProblem(int n, uint32_t seed, double noise_px, double outlier_share) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g(0, 1);
  Problem p;
  p.camera = Camera::astrobeeNavCam().scaled(640, 480);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  p.T_cam_world = makeRigid(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI * u(rng), axis)),
                            Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3);
  const Rigid3 T_world_cam = p.T_cam_world.inverse();
  while (static_cast<int>(p.points.size()) < n) {
    const double depth = 1.0 + 1.5 * (u(rng) + 1);
    const Eigen::Vector3d Xc(u(rng) * depth * 0.9, u(rng) * depth * 0.7, depth);
    const Eigen::Vector2d px = p.camera.project(Xc);
    if (px.x() < 0 || px.y() < 0 || px.x() > 639 || px.y() > 479) continue;
    p.points.push_back(T_world_cam * Xc);
    p.pixels.push_back(px + noise_px * Eigen::Vector2d(g(rng), g(rng)));
  }
  const int outliers = static_cast<int>(outlier_share * n);
  for (int i = 0; i < outliers; ++i)
    p.pixels[i] = Eigen::Vector2d(320 + 320 * u(rng), 240 + 240 * u(rng));
  return p;
}

double rotErr(const Rigid3& a, const Rigid3& b) { return rotationErrorDeg(a.linear(), b.linear()); }
double posErr(const Rigid3& a, const Rigid3& b) {
  return (a.inverse().translation() - b.inverse().translation()).norm();
}

TEST(AbsolutePose, ExactCorrespondences) {
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    const Problem p = makeProblem(60, seed, 0.0, 0.0);
    const auto r = estimateAbsolutePose(p.pixels, p.points, p.camera, {});
    ASSERT_TRUE(r.success) << seed;
    EXPECT_EQ(r.num_inliers, 60) << seed;
    EXPECT_LT(rotErr(r.T_cam_world, p.T_cam_world), 1e-6) << seed;
    EXPECT_LT(posErr(r.T_cam_world, p.T_cam_world), 1e-6) << seed;
    EXPECT_LT(r.rms_px, 1e-4) << seed;
  }
}

TEST(AbsolutePose, NoisyWithSixtyPercentOutliers) {
  for (uint32_t seed = 1; seed <= 10; ++seed) {
    const Problem p = makeProblem(200, seed, 1.0, 0.6);
    AbsolutePoseOptions o;
    o.seed = seed;
    const auto r = estimateAbsolutePose(p.pixels, p.points, p.camera, o);
    ASSERT_TRUE(r.success) << seed;
    EXPECT_LT(rotErr(r.T_cam_world, p.T_cam_world), 0.5) << seed;
    EXPECT_LT(posErr(r.T_cam_world, p.T_cam_world), 0.03) << seed;
    // About all 80 true inliers (1 px noise, 3 px bound) and few of the 120 outliers.
    EXPECT_GE(r.num_inliers, 72) << seed;
    int wrong = 0;
    for (int i = 0; i < 120; ++i) wrong += r.inliers[i];
    EXPECT_LE(wrong, 6) << seed;
  }
}

TEST(AbsolutePose, SameSeedSameResultAndTooFewPoints) {
  const Problem p = makeProblem(100, 3, 1.0, 0.5);
  AbsolutePoseOptions o;
  o.seed = 42;
  const auto a = estimateAbsolutePose(p.pixels, p.points, p.camera, o);
  const auto b = estimateAbsolutePose(p.pixels, p.points, p.camera, o);
  EXPECT_EQ(a.num_inliers, b.num_inliers);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.T_cam_world.matrix(), b.T_cam_world.matrix());
  const std::vector<Eigen::Vector2d> px(p.pixels.begin(), p.pixels.begin() + 3);
  const std::vector<Eigen::Vector3d> X(p.points.begin(), p.points.begin() + 3);
  EXPECT_FALSE(estimateAbsolutePose(px, X, p.camera, o).success);
}

// The one refinement: RANSAC without refinement, then refineOnInliers and inlierRmsPx, is
// exactly estimateAbsolutePose with refinement (the relocalizer times the two apart).
TEST(AbsolutePose, RefineOnInliersIsTheEstimatorsRefinement) {
  for (uint32_t seed : {5u, 6u, 7u}) {
    const Problem p = makeProblem(120, seed, 1.0, 0.3);
    AbsolutePoseOptions o;
    o.seed = seed;
    const auto joint = estimateAbsolutePose(p.pixels, p.points, p.camera, o);
    AbsolutePoseOptions ransac_only = o;
    ransac_only.refine = false;
    auto split = estimateAbsolutePose(p.pixels, p.points, p.camera, ransac_only);
    const double rms_before = split.rms_px;
    const bool kept = refineOnInliers(p.pixels, p.points, p.camera, o, split);
    split.rms_px = inlierRmsPx(p.pixels, p.points, p.camera, split);
    EXPECT_TRUE(kept) << seed;
    EXPECT_EQ(split.T_cam_world.matrix(), joint.T_cam_world.matrix()) << seed;
    EXPECT_EQ(split.inliers, joint.inliers) << seed;
    EXPECT_EQ(split.num_inliers, joint.num_inliers) << seed;
    EXPECT_EQ(split.rms_px, joint.rms_px) << seed;
    // Refinement on 1 px noise lowers the inliers' reprojection RMS.
    EXPECT_LT(split.rms_px, rms_before) << seed;
  }
}

// A pose that would lose more than 10% of its support is not taken; too few inliers: nothing.
TEST(AbsolutePose, RefineOnInliersKeepsSupport) {
  const Problem p = makeProblem(60, 9, 0.0, 0.0);
  AbsolutePoseOptions o;
  AbsolutePoseResult r;
  r.T_cam_world = p.T_cam_world;
  r.inliers.assign(p.pixels.size(), 0);
  r.num_inliers = 3;
  EXPECT_FALSE(refineOnInliers(p.pixels, p.points, p.camera, o, r));
  EXPECT_EQ(r.T_cam_world.matrix(), p.T_cam_world.matrix());
  EXPECT_EQ(inlierRmsPx(p.pixels, p.points, p.camera, AbsolutePoseResult{}), 0);
}

}  // namespace
}  // namespace semloc
