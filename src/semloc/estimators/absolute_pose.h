#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/geometry/pose.h"

namespace semloc {

struct AbsolutePoseOptions {
  double inlier_px = 3.0;     // reprojection error bound of an inlier (pixels)
  int max_iterations = 1000;  // RANSAC samples at most
  double confidence = 0.999;  // early exit once a better sample is this unlikely
  uint64_t seed = 0;          // semloc's own generator (util/random.h)
  bool refine = true;         // pose-only nonlinear refinement on the inliers (Cauchy loss)
  double cauchy_px = 1.0;     // scale of the Cauchy loss (pixels)
  int refine_iterations = 20;

  void Check() const;
};

struct AbsolutePoseResult {
  bool success = false;
  Rigid3 T_cam_world = Rigid3::Identity();  // x_cam = T_cam_world * X_world
  std::vector<char> inliers;
  int num_inliers = 0;
  double rms_px = 0;  // reprojection RMS over the inliers
  int iterations = 0;
};

// P3P RANSAC as in Astrobee's localizer: each sample takes 4 correspondences, Gao's P3P on
// the first three gives up to four poses, and the fourth picks the one that reprojects it best.
// The best pose by inlier count (reprojection error < inlier_px, points in front) is refined on
// its inliers and the inliers are recounted. pixels[i] <-> points_world[i].
AbsolutePoseResult estimateAbsolutePose(const std::vector<Eigen::Vector2d>& pixels,
                                        const std::vector<Eigen::Vector3d>& points_world,
                                        const Camera& camera, const AbsolutePoseOptions& options);

// One RANSAC sample's pose: Gao's P3P on the correspondences idx[0..2] (normalised
// coordinates), and the solution that reprojects idx[3] best. False when there is none, or it
// reprojects idx[3] no closer than inlier_px; T_cam_world is then unspecified.
bool poseFromSample(const std::vector<Eigen::Vector2d>& normalized,
                    const std::vector<Eigen::Vector2d>& pixels,
                    const std::vector<Eigen::Vector3d>& points_world, const size_t idx[4],
                    const Camera& camera, double inlier_px, Rigid3& T_cam_world);

// The refinement step of estimateAbsolutePose, for callers that time it apart (run RANSAC with
// refine = false, then this): refines result's pose on its inliers (refineAbsolutePose) and
// keeps the refined pose, with its recounted inliers, unless it has fewer than 90% of the
// inliers it started from. Returns whether the refined pose was kept. rms_px is not updated.
bool refineOnInliers(const std::vector<Eigen::Vector2d>& pixels,
                     const std::vector<Eigen::Vector3d>& points_world, const Camera& camera,
                     const AbsolutePoseOptions& options, AbsolutePoseResult& result);

// Reprojection RMS (pixels) over result's inliers; 0 without inliers (or without one inlier
// flag per pixel).
double inlierRmsPx(const std::vector<Eigen::Vector2d>& pixels,
                   const std::vector<Eigen::Vector3d>& points_world, const Camera& camera,
                   const AbsolutePoseResult& result);

// Pose-only refinement (Ceres, Cauchy loss) of T_cam_world on correspondences given as
// normalised undistorted coordinates; residuals are scaled by `focal` to pixels.
bool refineAbsolutePose(const std::vector<Eigen::Vector2d>& normalized,
                        const std::vector<Eigen::Vector3d>& points_world, double focal,
                        double cauchy_px, int iterations, Rigid3& T_cam_world);

// Reprojection error in pixels (infinity behind the camera).
double reprojectionErrorPx(const Camera& camera, const Rigid3& T_cam_world,
                           const Eigen::Vector3d& X_world, const Eigen::Vector2d& pixel);

}  // namespace semloc
