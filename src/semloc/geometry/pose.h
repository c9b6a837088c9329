#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace semloc {

// Rigid transforms. Naming: T_a_b maps points from frame b to frame a (x_a = T_a_b * x_b).
// Files store camera-to-world poses T_world_cam (TUM order tx ty tz qx qy qz qw).
using Rigid3 = Eigen::Isometry3d;

Rigid3 makeRigid(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);

// Relative pose of camera 0 seen from camera 1: x_c1 = T_c1_c0 * x_c0.
Rigid3 relativePose(const Rigid3& T_world_c0, const Rigid3& T_world_c1);

// Angle of a rotation (degrees, in [0, 180]), robust near 0 and 180.
double rotationAngleDeg(const Eigen::Matrix3d& R);
// Angle of R_a^T R_b: the rotation error between two orientations (degrees).
double rotationErrorDeg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);
// Angle between two vectors (degrees, in [0, 180]); 0 when either is zero.
double angleBetweenDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
// Two camera poses (camera-to-world) see the same place: centres within max_m metres and optical
// axes (camera +z) within max_axis_deg degrees (both inclusive).
bool viewsNear(const Rigid3& a, const Rigid3& b, double max_m, double max_axis_deg);
// Translation heading error (degrees). With fold_sign, min(e, 180 - e): the sign of a
// translation from an essential matrix is ambiguous.
double headingErrorDeg(const Eigen::Vector3d& t_est, const Eigen::Vector3d& t_gt, bool fold_sign);

Eigen::Matrix3d skew(const Eigen::Vector3d& v);

// Essential matrix E = [t]x R of the relative pose x_1 = R x_0 + t, so that x1' E x0 = 0.
Eigen::Matrix3d essentialFromPose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

// True when all entries are finite and the rotation block is orthonormal (within tol).
bool isValidRigid(const Rigid3& T, double tol = 1e-6);

}  // namespace semloc
