#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "semloc/camera/camera.h"
#include "semloc/estimators/triangulation.h"
#include "semloc/features/extractor.h"
#include "semloc/map/sparse_map.h"
#include "semloc/matching/matcher.h"
#include "semloc/retrieval/vocab_tree.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// Where a mapping sequence comes from. With only `dir`, the Astrobee dataset layout:
//   dir/gray.txt ("timestamp_ns gray/<ts>.png"), dir/groundtruth.txt (TUM, camera-to-world),
//   dir/undistorted_calib.txt, dir/detections.json (optional).
// Otherwise any images with a pose file and a camera file: `images` (a folder: every .png/.jpg
// in name order, or an image list like gray.txt), `poses` (a TUM trajectory matched by the
// list's timestamps, or "name tx ty tz qx qy qz qw" lines), `camera`.
struct SequenceSource {
  std::filesystem::path dir;
  std::optional<std::filesystem::path> images, poses, camera, detections;
};

struct SequenceImage {
  std::string name;  // key as listed (detections and map frames use it)
  std::filesystem::path path;
  int64_t timestamp_ns = 0;
  Rigid3 T_world_cam = Rigid3::Identity();
};

struct MapSequence {
  std::vector<SequenceImage> images;
  Camera camera;
  std::string camera_source;
  std::optional<DetectionSet> detections;
  std::string detections_source;
};

// Loads the list, the poses (exact timestamp, else interpolated between neighbours), the camera
// and the detections. Throws InputError naming the file.
MapSequence loadMapSequence(const SequenceSource& source);

struct MapBuildOptions {
  ExtractorOptions extractor;
  MatcherOptions matcher{.ratio = 0.8};
  // Keyframes: a frame is kept when it moved this far from the last keyframe in translation or
  // rotation (a threshold of 0 is unused; both 0 = every image).
  double keyframe_min_baseline_m = 0;
  double keyframe_min_rotation_deg = 0;
  // Pairs: temporal neighbours on each side plus the retrieval top-K of each frame.
  int temporal_neighbours = 3;
  int retrieval_candidates = 5;
  double epipolar_threshold_px = 2.0;  // symmetric epipolar distance (each image), pixels
  // Tracks and triangulation.
  int min_track_length = 2;
  double min_triangulation_angle_deg = 1.5;
  double max_reprojection_error_px = 3.0;
  BundleAdjustOptions bundle;  // points only by default; bundle.refine_poses for the full one
  VocabularyOptions vocabulary;
  std::string keep = "all";  // all | static
  // Survey-pose perturbation (per axis, normal; seeded by `seed`): simulates a misregistered map.
  double pose_noise_cm = 0, pose_noise_deg = 0;
  uint64_t seed = 0;
  // Worker threads (TBB) for features and matching; 0 = all cores. The map does not depend on it.
  int threads = 0;

  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
};

struct StageTiming {
  std::string stage;
  double seconds = 0;
};

struct MapBuildStats {
  int images = 0, keyframes = 0, pairs = 0, temporal_pairs = 0, retrieval_pairs = 0;
  size_t keypoints = 0, matches = 0, verified_matches = 0;
  size_t tracks = 0, tracks_inconsistent = 0, tracks_short = 0;
  size_t rejected_angle = 0, rejected_reprojection = 0, rejected_cheirality = 0;
  size_t landmarks_all = 0, landmarks = 0, observations = 0;
  double median_reprojection_px_before_ba = 0, median_reprojection_px = 0;
  double median_triangulation_angle_deg = 0;
  BundleAdjustReport bundle;
  std::vector<StageTiming> timings;
  double total_seconds = 0;

  nlohmann::json toJson() const;
  std::string toText() const;  // the build log
};

struct MapBuildResult {
  SparseMap map;
  MapBuildStats stats;
};

// progress(stage, done, total); called from one thread at a time (serialised), done increasing.
using BuildProgress = std::function<void(const std::string&, size_t, size_t)>;

// Builds a map from a sequence with known poses. `vocabulary`, when given, is used instead of
// training one on the map's descriptors. Deterministic: the same inputs give the same map.
MapBuildResult buildMap(const MapSequence& sequence, const MapBuildOptions& options,
                        const VocabularyTree* vocabulary = nullptr,
                        const BuildProgress& progress = {});

}  // namespace semloc
