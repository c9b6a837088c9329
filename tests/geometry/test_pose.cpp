#include <gtest/gtest.h>

#include "semloc/geometry/pose.h"

namespace semloc {
namespace {

TEST(Pose, RotationAngleMatchesAngleAxis) {
  for (double deg : {0.0, 1e-7, 0.5, 30.0, 90.0, 179.0, 180.0}) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
    EXPECT_NEAR(rotationAngleDeg(R), deg, 1e-9) << deg;
  }
}

TEST(Pose, RotationErrorIsSymmetric) {
  const Eigen::Matrix3d A = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Matrix3d B = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).matrix();
  EXPECT_NEAR(rotationErrorDeg(A, B), 0.2 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(rotationErrorDeg(B, A), 0.2 * 180 / M_PI, 1e-9);
}

TEST(Pose, HeadingErrorFoldsSign) {
  const Eigen::Vector3d t(1, 0, 0);
  EXPECT_NEAR(headingErrorDeg(-t, t, false), 180.0, 1e-9);
  EXPECT_NEAR(headingErrorDeg(-t, t, true), 0.0, 1e-9);
  EXPECT_NEAR(headingErrorDeg(Eigen::Vector3d(1, 1, 0), t, true), 45.0, 1e-9);
  EXPECT_NEAR(headingErrorDeg(Eigen::Vector3d(-1, 1, 0), t, true), 45.0, 1e-9);
}

TEST(Pose, RelativePoseMapsCamera0PointsIntoCamera1) {
  const Rigid3 Tw0 = makeRigid(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY())),
                               Eigen::Vector3d(1, 2, 3));
  const Rigid3 Tw1 =
      makeRigid(Eigen::Quaterniond(Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX())),
                Eigen::Vector3d(0, -1, 2));
  const Eigen::Vector3d Xw(0.3, 0.7, 5.0);
  const Eigen::Vector3d X0 = Tw0.inverse() * Xw, X1 = Tw1.inverse() * Xw;
  EXPECT_LT((relativePose(Tw0, Tw1) * X0 - X1).norm(), 1e-12);
}

TEST(Pose, EssentialFromPoseSatisfiesEpipolarConstraint) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0, 1, 0)).matrix();
  const Eigen::Vector3d t(0.5, 0.1, -0.2);
  const Eigen::Vector3d X0(0.2, -0.3, 4.0);
  const Eigen::Vector3d X1 = R * X0 + t;
  EXPECT_NEAR((X1 / X1.z()).dot(essentialFromPose(R, t) * (X0 / X0.z())), 0.0, 1e-12);
}

}  // namespace
}  // namespace semloc
