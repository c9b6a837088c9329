#include <gtest/gtest.h>

#include <fstream>

#include "semloc/evaluation/trajectory_metrics.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

Rigid3 pose(double x, double y, double z, double yaw_deg = 0) {
  return makeRigid(
      Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ())),
      {x, y, z});
}

TEST(TrajectoryMetrics, KnownErrorsGiveExactStatistics) {
  Trajectory gt, est;
  const double offsets[] = {0.0, 0.1, 0.2, 0.4, 0.3};  // position errors along x
  const double rot[] = {0.0, 1.0, 5.0, 2.0, 10.0};     // yaw errors
  for (int i = 0; i < 5; ++i) {
    const int64_t t = 1'000'000'000LL * (i + 1);
    gt.push_back({t, pose(i, 1, 2, 30)});
    est.push_back({t, pose(i + offsets[i], 1, 2, 30 + rot[i])});
  }
  gt.push_back({6'000'000'000LL, pose(5, 1, 2)});  // no estimate for this one
  const auto ev = evaluateTrajectory(est, gt);
  EXPECT_EQ(ev.groundtruth_frames, 6);
  EXPECT_EQ(ev.associated, 5);
  EXPECT_EQ(ev.missing, 1);
  EXPECT_NEAR(ev.ape_m.max, 0.4, 1e-12);
  EXPECT_NEAR(ev.ape_m.median, 0.2, 1e-12);
  EXPECT_NEAR(ev.ape_m.rmse, std::sqrt((0.01 + 0.04 + 0.16 + 0.09) / 5), 1e-12);
  EXPECT_NEAR(ev.ape_m.mean, 0.2, 1e-12);
  EXPECT_NEAR(ev.ape_m.min, 0.0, 1e-12);
  EXPECT_NEAR(ev.are_deg.max, 10.0, 1e-9);
  EXPECT_NEAR(ev.are_deg.median, 2.0, 1e-9);
  // Successes: frame 0 (0 m, 0 deg), 1 (0.1, 1), 2 (0.2, exactly 5 deg: within); frame 3 fails
  // on position (0.4 m), frame 4 on rotation (10 deg); the missing frame counts as a failure.
  EXPECT_TRUE(ev.frames[2].success);
  EXPECT_FALSE(ev.frames[3].success);
  EXPECT_FALSE(ev.frames[5].estimated);
  EXPECT_EQ(ev.successes, 3);
  EXPECT_NEAR(ev.success_rate, 0.5, 1e-12);
  EXPECT_NE(ev.toText().find("success rate: 0.500"), std::string::npos) << ev.toText();
}

TEST(TrajectoryMetrics, NanosecondAndSecondTimestampsAssociate) {
  test::TempDir tmp;
  std::ofstream(tmp / "gt.txt") << "1561133532000000000 0 0 0 0 0 0 1\n"
                                   "1561133532200000000 1 0 0 0 0 0 1\n";
  std::ofstream(tmp / "est.txt") << "1561133532.000 0.1 0 0 0 0 0 1\n"
                                    "1561133532.2004 1 0 0 0 0 0 1\n";  // 0.4 ms late
  const auto ev =
      evaluateTrajectory(readTrajectory(tmp / "est.txt"), readTrajectory(tmp / "gt.txt"));
  EXPECT_EQ(ev.associated, 2);
  EXPECT_NEAR(ev.ape_m.max, 0.1, 1e-9);
  TrajectoryEvalOptions strict;
  strict.max_time_diff_ns = 100'000;  // 0.1 ms
  EXPECT_EQ(
      evaluateTrajectory(readTrajectory(tmp / "est.txt"), readTrajectory(tmp / "gt.txt"), strict)
          .associated,
      1);
}

TEST(TrajectoryMetrics, Sim3AlignmentRemovesASimilarity) {
  Trajectory gt, est;
  const Eigen::AngleAxisd Rz(0.7, Eigen::Vector3d::UnitZ());
  for (int i = 0; i < 20; ++i) {
    const Rigid3 G = pose(std::cos(i * 0.3) * 2, std::sin(i * 0.5), 0.1 * i, 10 * i);
    gt.push_back({i, G});
    Rigid3 E = Rigid3::Identity();
    E.linear() = Rz.matrix() * G.linear();
    E.translation() = 2.5 * (Rz.matrix() * G.translation()) + Eigen::Vector3d(1, -2, 3);
    est.push_back({i, E});
  }
  EXPECT_GT(evaluateTrajectory(est, gt).ape_m.max, 1.0);
  TrajectoryEvalOptions o;
  o.align = Alignment::kSim3;
  const auto ev = evaluateTrajectory(est, gt, o);
  EXPECT_LT(ev.ape_m.max, 1e-9);
  EXPECT_LT(ev.are_deg.max, 1e-6);
  EXPECT_NEAR(ev.alignment_scale, 1 / 2.5, 1e-9);
  EXPECT_EQ(ev.success_rate, 1.0);
}

// The success bounds are inclusive (0.3 m and 5 deg count as within; a rounding slack of 1e-9
// absorbs the arithmetic): a rotation of exactly 5 deg about an oblique axis together with a
// position error of exactly 0.3 m succeeds, 5.01 deg or 0.301 m fails.
TEST(TrajectoryMetrics, SuccessBoundsAreInclusive) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, 0.4, -1.2).normalized();
  auto shifted = [&](const Rigid3& G, double deg, double m) {
    Rigid3 E = G;
    E.linear() = G.linear() * Eigen::AngleAxisd(deg * M_PI / 180, axis).toRotationMatrix();
    E.translation() = G.translation() + m * dir;
    return E;
  };
  Trajectory gt, est;
  const double deg[] = {5.0, 5.01, 5.0, 4.99};
  const double m[] = {0.3, 0.3, 0.301, 0.299};
  for (int i = 0; i < 4; ++i) {
    const Rigid3 G = pose(0.5 * i, -0.2, 0.1, 17.0 * i);
    gt.push_back({i * 200'000'000LL, G});
    est.push_back({i * 200'000'000LL, shifted(G, deg[i], m[i])});
  }
  const auto ev = evaluateTrajectory(est, gt);
  EXPECT_NEAR(ev.frames[0].rotation_deg, 5.0, 1e-9);
  EXPECT_NEAR(ev.frames[0].position_m, 0.3, 1e-12);
  EXPECT_TRUE(ev.frames[0].success);
  EXPECT_FALSE(ev.frames[1].success);
  EXPECT_FALSE(ev.frames[2].success);
  EXPECT_TRUE(ev.frames[3].success);
  EXPECT_NEAR(ev.success_rate, 0.5, 1e-12);
  EXPECT_NEAR(ev.are_deg.max, 5.01, 1e-9);
  EXPECT_NEAR(ev.ape_m.median, 0.3, 1e-12);
}

// Estimates without a ground-truth frame are counted but not evaluated; a ground-truth frame
// without an estimate is a failure. Ground truth in TUM seconds, estimate in nanoseconds.
TEST(TrajectoryMetrics, UnmatchedFramesOnBothSides) {
  test::TempDir tmp;
  std::ofstream(tmp / "gt.txt") << "# TUM seconds\n"
                                   "100.0 0 0 0 0 0 0 1\n"
                                   "100.2 1 0 0 0 0 0 1\n"
                                   "100.4 2 0 0 0 0 0 1\n";
  std::ofstream(tmp / "est.txt") << "100000000000 0 0 0.25 0 0 0 1\n"
                                    "100400000000 2 0 0 0 0 0 1\n"
                                    "100600000000 3 0 0 0 0 0 1\n";  // no ground truth
  const auto ev =
      evaluateTrajectory(readTrajectory(tmp / "est.txt"), readTrajectory(tmp / "gt.txt"));
  EXPECT_EQ(ev.groundtruth_frames, 3);
  EXPECT_EQ(ev.estimated_frames, 3);
  EXPECT_EQ(ev.associated, 2);
  EXPECT_EQ(ev.missing, 1);
  EXPECT_FALSE(ev.frames[1].estimated);
  EXPECT_EQ(ev.frames[1].timestamp_ns, 100'200'000'000LL);
  EXPECT_NEAR(ev.ape_m.max, 0.25, 1e-12);
  EXPECT_NEAR(ev.ape_m.rmse, std::sqrt(0.25 * 0.25 / 2), 1e-12);
  EXPECT_NEAR(ev.success_rate, 2.0 / 3.0, 1e-12);
  EXPECT_NE(ev.framesCsv().find("100200000000,0,nan,nan,0"), std::string::npos) << ev.framesCsv();
}

TEST(TrajectoryMetrics, BadInput) {
  EXPECT_THROW(evaluateTrajectory({}, {}), InputError);
  Trajectory gt = {{1, pose(0, 0, 0)}};
  Trajectory est = {{1, pose(0, 0, 0)}};
  est[0].T_world_cam.translation().x() = std::nan("");
  EXPECT_THROW(evaluateTrajectory(est, gt), InputError);
  TrajectoryEvalOptions o;
  o.align = Alignment::kSe3;
  EXPECT_THROW(evaluateTrajectory(gt, gt, o), InputError);  // too few frames to align
}

}  // namespace
}  // namespace semloc
