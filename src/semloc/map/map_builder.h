#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/estimators/triangulation.h"
#include "semloc/features/extractor.h"
#include "semloc/map/build_run.h"
#include "semloc/map/map_sequence.h"
#include "semloc/map/sparse_map.h"
#include "semloc/matching/matcher.h"
#include "semloc/retrieval/vocab_tree.h"

namespace semloc {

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

// Builds a map from a sequence with known poses. `vocabulary`, when given, is used instead of
// training one on the map's descriptors. Deterministic: the same inputs give the same map.
// The stages, in order: surveyPoses, selectKeyframes (keyframes.h); extractFeatures
// (map_features.h); trainVocabulary, selectPairs, matchAndVerify (image_pairs.h); buildTracks
// (tracks.h); triangulate, bundleAdjustMap, checkLandmarks (map_points.h); labelLandmarks,
// linkLandmarks (landmark_labels.h); with keep static, pruneMap (map_ops.h).
MapBuildResult buildMap(const MapSequence& sequence, const MapBuildOptions& options,
                        const VocabularyTree* vocabulary = nullptr,
                        const BuildProgress& progress = {});

}  // namespace semloc
