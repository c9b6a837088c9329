#include "semloc/geometry/pose.h"

#include <algorithm>
#include <cmath>

namespace semloc {

Rigid3 makeRigid(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  Rigid3 T = Rigid3::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

Rigid3 relativePose(const Rigid3& T_world_c0, const Rigid3& T_world_c1) {
  return T_world_c1.inverse() * T_world_c0;
}

double rotationAngleDeg(const Eigen::Matrix3d& R) {
  // atan2 of |axis*sin| and cos is accurate over the whole range, unlike acos of the trace.
  const Eigen::Vector3d v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double s = 0.5 * v.norm();
  const double c = 0.5 * (R.trace() - 1.0);
  return std::atan2(s, c) * 180.0 / M_PI;
}

double rotationErrorDeg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return rotationAngleDeg(R_a.transpose() * R_b);
}

bool viewsNear(const Rigid3& a, const Rigid3& b, double max_m, double max_axis_deg) {
  return (a.translation() - b.translation()).norm() <= max_m &&
         angleBetweenDeg(a.linear().col(2), b.linear().col(2)) <= max_axis_deg;
}

double angleBetweenDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (na == 0 || nb == 0) return 0;
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

double headingErrorDeg(const Eigen::Vector3d& t_est, const Eigen::Vector3d& t_gt, bool fold_sign) {
  const double e = angleBetweenDeg(t_est, t_gt);
  return fold_sign ? std::min(e, 180.0 - e) : e;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Matrix3d essentialFromPose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return skew(t) * R;
}

bool isValidRigid(const Rigid3& T, double tol) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < tol && R.determinant() > 0;
}

}  // namespace semloc
