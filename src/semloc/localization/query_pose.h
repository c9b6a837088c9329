#pragma once

#include <cstdint>
#include <vector>

#include "semloc/estimators/weighted_absolute_pose.h"
#include "semloc/localization/localization_result.h"
#include "semloc/localization/localizer_options.h"
#include "semloc/localization/map_matching.h"
#include "semloc/localization/query_features.h"
#include "semloc/map/sparse_map.h"

namespace semloc {

// A pose of the query from 2D-3D correspondences.
struct PoseEstimate {
  bool success = false;                     // inliers >= LocalizerOptions::min_inliers
  Rigid3 T_world_cam = Rigid3::Identity();  // camera-to-world (identity without a pose)
  int matches = 0;                          // correspondences given to RANSAC
  int inliers = 0;                          // 0 when RANSAC found no pose
  double rms_px = 0;
  double ms_ransac = 0, ms_refinement = 0;
};

// Stage 4: P3P RANSAC (estimators/estimateAbsolutePose) on the correspondences, then the
// refinement on its inliers (refineOnInliers), timed apart.
PoseEstimate estimatePose(const SparseMap& map, const QueryFeatures& query,
                          const std::vector<Correspondence2D3D>& corrs,
                          const LocalizerOptions& options, uint64_t seed);

// Stage 4 of semantic-weighted (and the fallback's union): each correspondence's weight from
// its semantics (semanticPriors), then P3P RANSAC with ordered sampling and a weighted score
// (estimators/estimateAbsolutePoseWeighted), then the refinement as in estimatePose. Without
// any semantics (every correspondence unlabelled) this is estimatePose.
PoseEstimate estimatePoseWeighted(const SparseMap& map, const QueryFeatures& query,
                                  const std::vector<Correspondence2D3D>& corrs,
                                  const ClassMasks& classes, const LocalizerOptions& options,
                                  uint64_t seed);

// The prior of every correspondence (LocalizerOptions::prior): weights, and movable marks for
// negative evidence.
WeightedCorrespondences semanticPriors(const SparseMap& map, const QueryFeatures& query,
                                       const std::vector<Correspondence2D3D>& corrs,
                                       const ClassMasks& classes,
                                       const SemanticPriorOptions& options);

// The share of the pose's support (correspondences reprojecting within bound_px under the
// camera-to-world pose) that is movable by matchSemantics; 0 without support.
double movableSupportShare(const SparseMap& map, const QueryFeatures& query,
                           const std::vector<Correspondence2D3D>& corrs, const ClassMasks& classes,
                           const Rigid3& T_world_cam, double bound_px);

// Whether the correspondence's landmark reprojects within bound_px of its query keypoint
// under T_cam_world.
bool reprojectsWithin(const SparseMap& map, const QueryFeatures& query, const Correspondence2D3D& c,
                      const Rigid3& T_cam_world, double bound_px);

// How many of the correspondences reproject within bound_px under the camera-to-world pose.
int poseSupport(const SparseMap& map, const QueryFeatures& query,
                const std::vector<Correspondence2D3D>& corrs, const Rigid3& T_world_cam,
                double bound_px);

// Copies the pose fields (success, pose, matches, inliers, RMS) into the result.
void applyPose(const PoseEstimate& pose, LocalizationResult& result);
// Adds the pose's RANSAC and refinement times to the result's.
void addPoseTimes(const PoseEstimate& pose, StageTimes& times);

}  // namespace semloc
