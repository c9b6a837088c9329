#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "semloc/geometry/pose.h"

namespace semloc {

// Multi-view triangulation from normalised undistorted image coordinates x = (X/Z, Y/Z) and the
// world-to-camera poses T_cam_world of the views.

// Linear (DLT) triangulation: the smallest right singular vector of the stacked constraints.
// Nothing when there are fewer than two views or the point is at infinity.
std::optional<Eigen::Vector3d> triangulateLinear(const std::vector<Rigid3>& T_cam_world,
                                                 const std::vector<Eigen::Vector2d>& x);

// Gauss-Newton refinement of the point minimising the squared normalised reprojection error.
Eigen::Vector3d refinePoint(const std::vector<Rigid3>& T_cam_world,
                            const std::vector<Eigen::Vector2d>& x, const Eigen::Vector3d& X0,
                            int iterations = 10);

// Normalised reprojection error of a world point in one view (infinity behind the camera).
double reprojectionError(const Rigid3& T_cam_world, const Eigen::Vector2d& x,
                         const Eigen::Vector3d& X);

// Largest angle (degrees) between the rays from the camera centres (world) to the point.
double maxTriangulationAngleDeg(const std::vector<Eigen::Vector3d>& centres,
                                const Eigen::Vector3d& X);

// Bundle adjustment (Ceres). Residuals are normalised reprojection errors scaled by `focal_px`,
// so thresholds and the robust loss scale are in pixels.
struct BundleAdjustOptions {
  bool refine_poses = false;   // false: points only, poses fixed (the default for known poses)
  std::string loss = "huber";  // none | huber | cauchy
  double loss_scale_px = 2.0;
  int max_iterations = 50;
  int fixed_poses = 2;  // refine_poses: the first N poses stay fixed (gauge and scale)

  void Check() const;
};

struct BundleObservation {
  int camera = 0;
  int point = 0;
  Eigen::Vector2d x;  // normalised undistorted
};

struct BundleAdjustReport {
  double initial_rms_px = 0, final_rms_px = 0;
  int iterations = 0;
  bool usable = false;
  std::string solver;
};

// Refines `points` (and `T_cam_world` with refine_poses) in place. Single-threaded so that the
// result is the same on every run.
BundleAdjustReport bundleAdjust(std::vector<Rigid3>& T_cam_world,
                                std::vector<Eigen::Vector3d>& points,
                                const std::vector<BundleObservation>& observations, double focal_px,
                                const BundleAdjustOptions& options);

}  // namespace semloc
