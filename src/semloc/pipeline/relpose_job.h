#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "semloc/io/pairs_file.h"
#include "semloc/pipeline/hloc_pairs.h"
#include "semloc/pipeline/relpose_stats.h"
#include "semloc/pipeline/two_view.h"

namespace semloc {

// A batch of two-view pairs, as `semloc relpose` runs it.
struct RelposeJob {
  std::filesystem::path images_dir;
  std::vector<std::pair<std::string, std::string>> pairs;  // image names relative to images_dir
  // Detections JSON (keys as the pair names), or a folder of YOLO label files (<stem>.txt).
  std::optional<std::filesystem::path> detections;
  std::optional<std::filesystem::path> poses;    // TUM trajectory or "name pose" file
  std::optional<std::filesystem::path> camera;   // camera file; else found beside the images
  std::optional<std::filesystem::path> classes;  // class set JSON; else the detections' own
  TwoViewOptions options;
  // hloc's features.h5 / matches.h5 for the pairs (names as in the pairs list): their matches
  // instead of semloc's extraction and matching, in mode baseline or post (runTwoViewExternal).
  std::optional<HlocMatchFiles> hloc;
  std::filesystem::path out_dir;
  bool draw = false;  // write <out>/draw/<a>__<b>.png per pair
};

struct RelposePairRecord {
  std::string image_a, image_b;
  int keypoints_a = 0, keypoints_b = 0;
  int matches = 0, inliers = 0;
  bool has_groundtruth = false;
  TwoViewEvaluation eval;  // valid when has_groundtruth (estimated is always set)
  double ms_features = 0, ms_matching = 0, ms_pose = 0;
};

struct RelposeSummary {
  std::string mode;
  std::string camera_source;   // file used, or "assumed (...)"
  std::string matches_source;  // "semloc" or "hloc FEATURES MATCHES"
  std::vector<RelposePairRecord> records;
  double mean_matches = 0, mean_inliers = 0;
  int estimated = 0;
  bool has_groundtruth = false;
  RelposeGroupStats translation;    // pairs with a baseline
  RelposeGroupStats rotation_only;  // |t_gt| < rotation_only_baseline

  nlohmann::json toJson() const;
  std::string toText() const;  // human-readable summary
  std::string toCsv() const;   // one row per pair
};

// Runs every pair; writes <out>/pairs.csv and <out>/summary.json atomically (and the drawings).
// `progress(done, total)` is called after each pair when given. Throws InputError on bad input.
RelposeSummary runRelposeJob(const RelposeJob& job,
                             const std::function<void(size_t, size_t)>& progress = {});

}  // namespace semloc
