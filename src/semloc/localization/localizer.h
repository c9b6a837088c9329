#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semloc/estimators/absolute_pose.h"
#include "semloc/geometry/pose.h"
#include "semloc/map/sparse_map.h"
#include "semloc/matching/matcher.h"
#include "semloc/semantic/detections.h"

namespace semloc {

// Named configurations of the relocalizer (one code path, see docs/ARCHITECTURE.md).
enum class LocalizationMode {
  kBaseline,          // no semantics
  kSemantic,          // the paper: static-class boxes only, class-consistent 2D-3D matches
  kSemanticFallback,  // semantic; when too few inliers, add unlabelled keypoints outside movables
  kExcludeMovable,    // everything except keypoints inside movable-class boxes
};
std::string localizationModeName(LocalizationMode mode);
LocalizationMode localizationModeFromName(const std::string& name);  // throws OptionError
const std::vector<std::string>& localizationModeNames();

struct LocalizerOptions {
  LocalizationMode mode = LocalizationMode::kSemantic;
  int candidates = 20;  // vocabulary-tree candidates matched (ranked by landmark matches)
  MatcherOptions matcher{.ratio = 0.7};
  int early_break_landmarks = 100;  // stop matching candidates after this many landmarks (0 = off)
  // Candidates must lie near the best-scored one (camera centres within this many metres and
  // optical axes within this many degrees): a query is in one place, and far candidates only
  // bring matches of look-alike objects elsewhere (the module's mirrored walls). 0 = off
  // (Astrobee: every candidate).
  double neighbourhood_m = 1.0;
  double neighbourhood_deg = 40;
  bool essential_check = false;   // per candidate: keep only matches consistent with an E
  double essential_px = 2.0;      // its inlier bound (pixels)
  int essential_min_inliers = 8;  // candidates with fewer E inliers are dropped
  AbsolutePoseOptions ransac;     // 3 px, 1000 iterations, Cauchy refinement
  int min_inliers = 10;           // success bound
  int fallback_inliers = 20;      // semantic-fallback: accept the semantic pose at this many
  // semantic-fallback, beyond the issue: a semantic pose with >= fallback_inliers inliers is
  // checked against the whole image: the unlabelled matches are added as below T and RANSAC
  // runs on the union; the semantic pose stands when its inliers among the union's
  // correspondences are >= this share of the union pose's inliers, else the union pose is taken
  // (look-alike objects of the opposite wall give consistent wrong semantic poses). 0 = off.
  double fallback_agreement = 0.5;
  uint64_t seed = 0;             // per-query RANSAC seed (the batch runner mixes in the frame)
  bool force_extractor = false;  // allow extractor settings other than the map's
  // Fill LocalizationResult's picture fields (query keypoints, best map frame, its 2D-2D
  // correspondences). Off by default: the hot path is unchanged.
  bool keep_matches = false;

  void Check() const;  // throws OptionError
  nlohmann::json toJson() const;
};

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

// The relocalizer: one loaded map, read-only; localize() is const and safe to call from many
// threads at once (every random choice is seeded by the `seed` argument).
class Localizer {
 public:
  // Keeps a reference to `map` (it must outlive the localizer). Builds the matching indexes of
  // every map frame once. Throws OptionError on bad options or extractor settings that differ
  // from the map's (unless force_extractor).
  Localizer(const SparseMap& map, const LocalizerOptions& options);
  ~Localizer();
  Localizer(const Localizer&) = delete;
  Localizer& operator=(const Localizer&) = delete;

  // Localizes an 8-bit grayscale image of the map's camera (same size) with its detections.
  LocalizationResult localize(const cv::Mat& gray, const std::vector<Detection>& detections) const {
    return localize(gray, detections, options_.seed);
  }
  LocalizationResult localize(const cv::Mat& gray, const std::vector<Detection>& detections,
                              uint64_t seed) const;

  const LocalizerOptions& options() const { return options_; }
  const SparseMap& map() const { return map_; }

  struct Impl;

 private:
  const SparseMap& map_;
  LocalizerOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semloc
