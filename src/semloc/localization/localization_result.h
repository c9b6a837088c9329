#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semloc/geometry/pose.h"

namespace semloc {

// Milliseconds per stage of one query.
struct StageTimes {
  double features = 0, retrieval = 0, matching = 0, ransac = 0, refinement = 0, total = 0;
};

// One 2D-2D correspondence between the query and a map frame (LocalizerOptions::keep_matches).
struct FrameMatch {
  int query = -1;         // index into LocalizationResult::query_keypoints
  int map_keypoint = -1;  // index into the map frame's keypoints
  bool inlier = false;    // its landmark reprojects within the RANSAC bound under the final pose
};

struct LocalizationResult {
  bool success = false;                     // inliers >= min_inliers
  Rigid3 T_world_cam = Rigid3::Identity();  // camera-to-world (valid when inliers >= 4)
  int keypoints = 0;                        // query keypoints extracted
  int candidates = 0;                       // map frames matched
  int matches = 0;                          // 2D-3D correspondences given to RANSAC
  int inliers = 0;
  double rms_px = 0;
  std::string match_set = "none";  // all | semantic | semantic+unlabelled | non-movable | none
  StageTimes ms;

  // Filled only with LocalizerOptions::keep_matches (for a picture of the result):
  std::vector<cv::KeyPoint> query_keypoints;  // every keypoint extracted from the query
  // The matched candidate frame (map frame index) with the most inliers under the final pose
  // (ties: more matches, then retrieval order); -1 when nothing was matched.
  int best_frame = -1;
  // The query's matches to best_frame (every match of the candidate, before each landmark is
  // taken once), in query keypoint order.
  std::vector<FrameMatch> frame_matches;
};

}  // namespace semloc
