#pragma once

// The data handed from one stage of buildMap to the next (map_builder.cpp calls the stages in
// order: keyframes.h, map_features.h, image_pairs.h, tracks.h, map_points.h, landmark_labels.h).

#include <Eigen/Core>
#include <cstddef>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "semloc/estimators/triangulation.h"
#include "semloc/geometry/pose.h"
#include "semloc/map/sparse_map.h"

namespace semloc {

// Stage 1: the images kept as keyframes and their (possibly perturbed) survey poses.
struct Keyframes {
  std::vector<int> image;           // index into the sequence's images
  std::vector<Rigid3> T_world_cam;  // per keyframe, camera-to-world
  size_t size() const { return image.size(); }
};

// Stage 2: the map's frames with keypoints, descriptors and labels, and every keypoint in
// normalized image coordinates (the geometry of the later stages).
struct MapFeatures {
  std::vector<MapFrame> frames;
  std::vector<std::vector<Eigen::Vector2d>> normalized;  // per frame, per keypoint
  int descriptor_norm = cv::NORM_L2;
  size_t keypoints = 0;
};

// Stage 4: the frame pairs to match (a < b, ascending), the first `temporal` of them temporal
// neighbours before the retrieval pairs were added.
struct ImagePairs {
  std::vector<std::pair<int, int>> pairs;
  int temporal = 0;
};

// Stage 5: the matches of one pair (query = frame a, train = frame b) that agree with the
// known poses, and the number before that check.
struct PairMatches {
  int a = 0, b = 0;
  size_t raw = 0;
  std::vector<cv::DMatch> verified;
};

// Stage 6: one observation per frame of a 3D point, sorted by frame.
using Track = std::vector<Observation>;

struct TrackSet {
  std::vector<Track> tracks;  // consistent and long enough, in order of their first keypoint
  size_t all = 0;             // connected components of two or more keypoints
  size_t inconsistent = 0;    // two keypoints of one frame
  size_t too_short = 0;       // fewer observations than the minimum track length
};

// The cameras of the keyframes as the geometry stages use them.
struct KeyframeViews {
  double focal = 1;                                      // mean focal length, pixels
  std::vector<Rigid3> T_cam_world;                       // per keyframe
  std::vector<Eigen::Vector3d> centres;                  // per keyframe, world frame
  std::vector<std::vector<Eigen::Vector2d>> normalized;  // per keyframe, per keypoint
};

// Stage 7: the triangulated points with the observations that passed the checks.
struct TriangulatedPoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<Track> observations;  // per point
  size_t rejected_angle = 0, rejected_reprojection = 0, rejected_cheirality = 0;
};

// Stage 8: bundle adjustment's report and the median reprojection error before it.
struct BundleResult {
  BundleAdjustReport report;
  double median_reprojection_px_before = 0;
};

// Stage 9: landmarks that pass the checks after bundle adjustment (not yet labelled or linked),
// with the reprojection errors (pixels) and triangulation angles (degrees) of those kept.
struct CheckedLandmarks {
  std::vector<Landmark> landmarks;
  size_t rejected = 0;
  std::vector<double> errors_px, angles_deg;
};

}  // namespace semloc
