#include <gtest/gtest.h>

#include <fstream>

#include "semloc/io/trajectory.h"
#include "semloc/util/error.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

TEST(Trajectory, TimestampsNanosecondsAndTumSeconds) {
  EXPECT_EQ(parseTimestamp("1561133532123456789"), 1561133532123456789LL);
  EXPECT_EQ(parseTimestamp("1561133532.5"), 1561133532500000000LL);
  EXPECT_THROW(parseTimestamp("12a"), InputError);
}

TEST(Trajectory, WriteReadRoundTripIsExact) {
  test::TempDir tmp;
  Trajectory t;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    t.push_back({1561133532000000000LL + i * 200000000LL,
                 makeRigid(q, Eigen::Vector3d(0.1 * i, -2.0, 3.3333333333))});
  }
  writeTrajectory(tmp / "t.txt", t);
  const Trajectory r = readTrajectory(tmp / "t.txt");
  ASSERT_EQ(r.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(r[i].timestamp_ns, t[i].timestamp_ns);
    EXPECT_LT((r[i].T_world_cam.matrix() - t[i].T_world_cam.matrix()).norm(), 1e-14);
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "t.txt.tmp"));
}

TEST(Trajectory, BadLinesNameFileAndLine) {
  test::TempDir tmp;
  std::ofstream(tmp / "bad.txt") << "# header\n1 0 0 0 0 0 0 1\n2 0 nan 0 0 0 0 1\n";
  try {
    readTrajectory(tmp / "bad.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:3"), std::string::npos) << e.what();
  }
  std::ofstream(tmp / "zero.txt") << "1 0 0 0 0 0 0 0\n";
  EXPECT_THROW(readTrajectory(tmp / "zero.txt"), InputError);
  std::ofstream(tmp / "short.txt") << "1 0 0 0\n";
  EXPECT_THROW(readTrajectory(tmp / "short.txt"), InputError);
  EXPECT_THROW(readTrajectory(tmp / "missing.txt"), InputError);
}

TEST(Trajectory, NamedPosesAndImageList) {
  test::TempDir tmp;
  std::ofstream(tmp / "poses.txt") << "a.png 1 2 3 0 0 0 1\nb.png 0 0 0 0 0 1 0\n";
  std::ofstream(tmp / "gray.txt") << "100 gray/100.png\n200 gray/200.png\n";
  const auto poses = readNamedPoses(tmp / "poses.txt");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_NEAR(poses.at("a.png").translation().x(), 1.0, 0);
  EXPECT_NEAR(rotationAngleDeg(poses.at("b.png").linear()), 180.0, 1e-9);
  const auto list = readImageList(tmp / "gray.txt");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[1].first, 200);
  EXPECT_EQ(list[1].second, "gray/200.png");
  EXPECT_FALSE(looksLikeTrajectory(tmp / "poses.txt"));
  std::ofstream(tmp / "traj.txt") << "100 1 2 3 0 0 0 1\n";
  EXPECT_TRUE(looksLikeTrajectory(tmp / "traj.txt"));
}

}  // namespace
}  // namespace semloc
