#include <gtest/gtest.h>

#include <fstream>

#include "semloc/io/pose_lookup.h"
#include "support/test_paths.h"

namespace semloc {
namespace {

double x(const std::optional<Rigid3>& T) { return T->translation().x(); }

TEST(PoseLookup, NamedPosesByExactOrBareName) {
  test::TempDir tmp;
  std::ofstream(tmp / "poses.txt") << "gray/a.png 1 0 0 0 0 0 1\nb.png 2 0 0 0 0 0 1\n";
  const PoseLookup plain(tmp / "poses.txt");
  EXPECT_FALSE(plain.isTrajectory());
  EXPECT_DOUBLE_EQ(x(plain.find("gray/a.png")), 1);
  EXPECT_DOUBLE_EQ(x(plain.find("other/b.png")), 2);  // the image's bare name
  EXPECT_FALSE(plain.find("a.png"));                  // the pose's bare name is not a key
  EXPECT_FALSE(plain.find("c.png"));
  const PoseLookup bare(tmp / "poses.txt", {.index_bare_pose_names = true});
  EXPECT_DOUBLE_EQ(x(bare.find("a.png")), 1);
  EXPECT_DOUBLE_EQ(x(bare.find("elsewhere/a.png")), 1);
}

TEST(PoseLookup, TrajectoryExactOrInterpolated) {
  test::TempDir tmp;
  // Out of time order: the interpolating lookup sorts.
  std::ofstream(tmp / "traj.txt") << "300 3 0 0 0 0 0 1\n100 1 0 0 0 0 0 1\n";
  const PoseLookup exact(tmp / "traj.txt");
  EXPECT_TRUE(exact.isTrajectory());
  EXPECT_DOUBLE_EQ(x(exact.at(100)), 1);
  EXPECT_FALSE(exact.at(150));
  const PoseLookup interp(tmp / "traj.txt", {.interpolate = true});
  EXPECT_DOUBLE_EQ(x(interp.at(300)), 3);
  EXPECT_DOUBLE_EQ(x(interp.at(150)), 1.5);
  EXPECT_FALSE(interp.at(99));
  EXPECT_FALSE(interp.at(301));
}

TEST(PoseLookup, TrajectoryByNameThroughTheImageListOrTheStem) {
  test::TempDir tmp;
  std::ofstream(tmp / "traj.txt") << "100 1 0 0 0 0 0 1\n200 2 0 0 0 0 0 1\n";
  std::ofstream(tmp / "gray.txt") << "200 gray/x.png\n";
  PoseLookup lookup(tmp / "traj.txt");
  EXPECT_DOUBLE_EQ(x(lookup.find("100.png")), 1);  // numeric stem
  EXPECT_FALSE(lookup.find("x.png"));
  lookup.addImageList(tmp / "gray.txt");
  EXPECT_DOUBLE_EQ(x(lookup.find("gray/x.png")), 2);
  EXPECT_DOUBLE_EQ(x(lookup.find("x.png")), 2);
  EXPECT_FALSE(lookup.find("150.png"));  // no interpolation
}

}  // namespace
}  // namespace semloc
