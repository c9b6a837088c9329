#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "semloc/estimators/triangulation.h"
#include "semloc/util/error.h"

namespace semloc {
namespace {

// Cameras on a line looking down +z; T_cam_world of camera i.
std::vector<Rigid3> cameras(int n) {
  std::vector<Rigid3> T;
  for (int i = 0; i < n; ++i) {
    Rigid3 T_world_cam =
        makeRigid(Eigen::Quaterniond(Eigen::AngleAxisd(0.02 * i, Eigen::Vector3d::UnitY())),
                  Eigen::Vector3d(0.2 * i, 0.01 * i, 0));
    T.push_back(T_world_cam.inverse());
  }
  return T;
}

Eigen::Vector2d project(const Rigid3& T_cam_world, const Eigen::Vector3d& X) {
  const Eigen::Vector3d p = T_cam_world * X;
  return p.head<2>() / p.z();
}

TEST(Triangulation, LinearIsExactWithoutNoise) {
  const auto T = cameras(4);
  const Eigen::Vector3d X(0.3, -0.2, 3.0);
  std::vector<Eigen::Vector2d> x;
  for (const auto& t : T) x.push_back(project(t, X));
  const auto Y = triangulateLinear(T, x);
  ASSERT_TRUE(Y.has_value());
  EXPECT_LT((*Y - X).norm(), 1e-9);
  EXPECT_FALSE(triangulateLinear({T[0]}, {x[0]}).has_value());
  std::vector<Eigen::Vector3d> centres;
  for (const auto& t : T) centres.push_back(t.inverse().translation());
  EXPECT_NEAR(maxTriangulationAngleDeg(centres, X), angleBetweenDeg(X - centres[0], X - centres[3]),
              1e-9);
  EXPECT_EQ(reprojectionError(T[0], x[0], Eigen::Vector3d(0, 0, -5)),
            std::numeric_limits<double>::infinity());
}

TEST(Triangulation, NonlinearRefinementReducesReprojectionError) {
  const auto T = cameras(5);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.5 / 500);  // 0.5 px at f = 500
  double lin = 0, ref = 0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d X(-0.5 + 0.02 * k, 0.1, 2.5 + 0.01 * k);
    std::vector<Eigen::Vector2d> x;
    for (const auto& t : T) x.push_back(project(t, X) + Eigen::Vector2d(noise(rng), noise(rng)));
    const Eigen::Vector3d Y0 = *triangulateLinear(T, x);
    const Eigen::Vector3d Y = refinePoint(T, x, Y0);
    for (size_t i = 0; i < T.size(); ++i) {
      lin += std::pow(reprojectionError(T[i], x[i], Y0), 2);
      ref += std::pow(reprojectionError(T[i], x[i], Y), 2);
    }
    EXPECT_LT((Y - X).norm(), 0.05);
  }
  EXPECT_LE(ref, lin + 1e-15);
}

TEST(BundleAdjustment, PointsOnlyAndFull) {
  auto T = cameras(6);
  std::vector<Eigen::Vector3d> truth, points;
  std::vector<BundleObservation> obs;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.05);
  for (int k = 0; k < 60; ++k) {
    const Eigen::Vector3d X(-0.6 + 0.02 * k, -0.3 + 0.01 * (k % 7), 2.0 + 0.05 * (k % 5));
    truth.push_back(X);
    points.push_back(X + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    for (int i = 0; i < 6; ++i) obs.push_back({i, k, project(T[i], X)});
  }
  BundleAdjustOptions o;
  auto p1 = points;
  const auto r1 = bundleAdjust(T, p1, obs, 500, o);
  EXPECT_TRUE(r1.usable);
  EXPECT_GT(r1.initial_rms_px, 1.0);
  EXPECT_LT(r1.final_rms_px, 1e-3);
  for (size_t k = 0; k < truth.size(); ++k) EXPECT_LT((p1[k] - truth[k]).norm(), 1e-4);
  // Full: perturbed poses (but the two fixed ones) come back to the truth.
  auto T2 = T;
  for (size_t i = 2; i < T2.size(); ++i) T2[i].translation() += Eigen::Vector3d(0.01, -0.01, 0.005);
  auto p2 = points;
  o.refine_poses = true;
  o.loss = "cauchy";
  const auto r2 = bundleAdjust(T2, p2, obs, 500, o);
  EXPECT_LT(r2.final_rms_px, 1e-2);
  for (size_t i = 0; i < T.size(); ++i)
    EXPECT_LT((T2[i].translation() - T[i].translation()).norm(), 1e-4) << i;
  o.loss = "bogus";
  EXPECT_THROW(o.Check(), OptionError);
}

}  // namespace
}  // namespace semloc
