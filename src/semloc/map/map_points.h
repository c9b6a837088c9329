#pragma once

#include <vector>

#include "semloc/estimators/triangulation.h"
#include "semloc/map/build_run.h"
#include "semloc/map/map_stages.h"

namespace semloc {

// The keyframes' cameras from their poses (T_world_cam) and normalized keypoints.
KeyframeViews keyframeViews(const std::vector<Rigid3>& T_world_cam,
                            std::vector<std::vector<Eigen::Vector2d>> normalized, double focal);

struct PointCheckOptions {
  double min_triangulation_angle_deg = 1.5;
  double max_reprojection_error_px = 3.0;
};

enum class TriangulationOutcome { kOk, kSmallAngle, kReprojection, kCheirality };

// One track's point: linear triangulation refined nonlinearly, then the angle and reprojection
// checks. While the reprojection check fails and two or more observations remain, the worst
// observation is dropped and the point triangulated again. On kOk, X and kept are set.
TriangulationOutcome triangulateTrack(Track obs, const KeyframeViews& views,
                                      const PointCheckOptions& options, Eigen::Vector3d& X,
                                      Track& kept);

// Stage 7: triangulateTrack for every track, in order (progress every 256 tracks).
TriangulatedPoints triangulate(const std::vector<Track>& tracks, const KeyframeViews& views,
                               const PointCheckOptions& options, const BuildRun& run);

// Stage 8: bundle adjustment of the points (and views.T_cam_world with refine_poses, which then
// also sets the frames' poses), in place.
BundleResult bundleAdjustMap(KeyframeViews& views, TriangulatedPoints& points,
                             std::vector<MapFrame>& frames, const BundleAdjustOptions& options);

// Stage 9a: the landmarks after bundle adjustment: each point keeps the observations within the
// reprojection threshold, and is rejected with fewer than two or below the triangulation angle
// (camera centres from views.T_cam_world). Sets position, observations and the mean
// reprojection error; class and links come after (labelLandmarks, linkLandmarks).
CheckedLandmarks checkLandmarks(const TriangulatedPoints& points, const KeyframeViews& views,
                                const PointCheckOptions& options);

}  // namespace semloc
