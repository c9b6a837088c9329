#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "semloc/map/sparse_map.h"
#include "semloc/pipeline/hloc_pairs.h"
#include "semloc/pipeline/two_view.h"
#include "semloc/report/table.h"

namespace semloc {

// The paper's image-matching experiment on a map and the query sequences of a dataset: each
// query frame is paired with the single most similar map frame by the map's vocabulary tree
// (query features extracted with the map's extractor over the whole image), and the relative
// pose of the pair is estimated in each two-view mode (runTwoView, the map's extractor) and
// evaluated against the ground truth (the survey's and the query's groundtruth.txt).
struct RelposeExperimentOptions {
  std::vector<std::string> sequences;  // empty: every sequence folder except map_survey
  std::vector<TwoViewMode> modes = {TwoViewMode::kBaseline, TwoViewMode::kPre, TwoViewMode::kPost,
                                    TwoViewMode::kWeighted};
  // Matcher, pose, correct-match and accuracy settings; `extractor` and `mode` are replaced by
  // the map's extractor and each mode in turn. static_only (default): pre/post on the static
  // classes only, the paper's filter; false: every detected class.
  TwoViewOptions two_view;
  int max_frames = 0;  // per sequence, evenly spaced (first and last kept); 0 = every frame
  int threads = 0;     // TBB workers over frames (0 = all cores); results do not depend on it
  // The two-view extractor when it differs from the map's (the learned rows: xfeat with
  // two_view.matcher = MatcherOptions::mutualNearest()). Retrieval still uses the map's extractor
  // and vocabulary, so the query-map pairs are those of the map's own experiment.
  std::optional<ExtractorOptions> pair_extractor;
  // hloc's features.h5 / matches.h5 as the pairs' matches (runTwoViewExternal; modes baseline
  // and post only, no pair_extractor). hloc's image names are relative to the dataset folder
  // (<sequence>/gray/<ts>.png, map_survey/gray/<ts>.png), as in hloc_pairs.txt, which
  // writeRelposeTables writes for hloc's matcher. Retrieval still uses the map's extractor.
  std::optional<HlocMatchFiles> hloc;
  // The detections file of every sequence folder (map survey and queries): detections.json (the
  // simulated detector), detections_gt.json, or another detector's output there.
  std::string detections_file = "detections.json";

  void Check() const;  // throws OptionError
};

// One query frame in one mode.
struct RelposeExperimentPair {
  std::string sequence, mode;
  std::string query;      // the query's image key (gray/<ts>.png)
  std::string map_frame;  // the retrieved map frame's name ("" when retrieval found none)
  int map_frame_index = -1;
  double retrieval_score = 0;
  double baseline_m = 0;  // true distance between the two camera centres
  int keypoints_query = 0, keypoints_map = 0, matches = 0, inliers = 0;
  bool pose_rotation_only = false;  // the estimate is a rotation-only model
  TwoViewEvaluation eval;           // eval.rotation_only: the true pair is rotation-only
  double ms_features = 0, ms_matching = 0, ms_pose = 0;
};

// Statistics of one sequence (or "all") in one mode.
struct RelposeModeStats {
  std::string sequence, mode;
  int pairs = 0, estimated = 0, accurate = 0;
  double estimated_rate = 0, accurate_rate = 0;  // over all pairs (0 when there are none)
  // Over estimated pairs that are not rotation-only (NaN when there are none):
  int translation_pairs = 0, translation_estimated = 0;
  double mean_heading_deg = 0, mean_rotation_deg = 0;
  double median_heading_deg = 0, median_rotation_deg = 0;
  // Medians over every translation pair, a pair without an estimate counting as 90 deg heading
  // and 180 deg rotation error (RelposeGroupStats); NaN when the group has no pair.
  double median_all_heading_deg = 0, median_all_rotation_deg = 0;
  double mean_correct_ratio = 0;  // over all pairs (a pair without matches counts 0)
  double mean_matches = 0, mean_inliers = 0;
  // Rotation-only pairs (true baseline under CorrectMatchOptions::rotation_only_baseline),
  // counted apart: their count, how many were estimated and the mean rotation error (NaN: none).
  int rotation_only_pairs = 0, rotation_only_estimated = 0;
  double rotation_only_mean_rotation_deg = 0;

  nlohmann::json toJson() const;
};

struct RelposeExperiment {
  std::string dataset_dir;
  std::vector<std::string> sequences;        // row order (the table adds a pooled row "all")
  std::vector<std::string> modes;            // column order
  std::vector<RelposeExperimentPair> pairs;  // sequence, frame, mode order
  std::vector<RelposeModeStats> stats;       // per sequence (then "all") and mode
  nlohmann::json settings;                   // extractor, matcher, options
  // Cost (not in the tables or the pairs CSV, which are reproducible):
  int threads = 0;
  double wall_seconds = 0;
  double mean_ms_retrieval = 0;  // per query frame: load, extraction, vocabulary query
  double mean_ms_pair = 0;       // per pair and mode: runTwoView (features + matching + pose)

  const RelposeModeStats* find(const std::string& sequence, const std::string& mode) const;

  // The tables, in this order (rows: sequences, then "all" pooled over every pair):
  //   "Relative pose error (deg)": groups "error t (deg)" (translation heading) and
  //       "error R (deg)", means over the estimated pairs with a baseline, columns = modes
  //       (lower better)
  //   "Relative pose error over all pairs (deg)": groups "median t, all pairs (deg)" and
  //       "median R, all pairs (deg)" over every pair with a baseline, a pair without an
  //       estimate counting as 90 deg heading and 180 deg rotation error (lower better)
  //   "Correct matches and success": groups "avg correct match ratio" and "success rate"
  //       (= estimated rate: an essential matrix or rotation was estimated; higher better)
  //   "Accuracy and rotation-only pairs": groups "accurate rate" (higher better),
  //       "rotation-only error R (deg)" (lower better), and "rotation-only" / "pairs" (count)
  std::vector<Table> tables() const;
  // {"dataset_dir", "sequences", "modes", "settings", "stats": [...], "timing": {...},
  //  "tables": [...]} (the pairs are in relpose_pairs.csv)
  nlohmann::json toJson() const;
  std::string toMarkdown() const;
  std::string toCsv() const;     // the tables in long format (tablesToLongCsv)
  std::string pairsCsv() const;  // one row per pair and mode (no timings)
  // The query-map pairs as hloc's pairs file: "<sequence>/<query key> map_survey/<map frame>"
  // per query frame with a retrieved map frame (names relative to the dataset folder).
  std::string hlocPairs() const;
};

// progress(done, total) over query frames, called from one thread at a time.
using RelposeProgress = std::function<void(size_t, size_t)>;

// Runs the experiment. Throws InputError naming the file on a missing sequence, image,
// ground truth, detections or a map frame not in map_survey; OptionError on bad options.
RelposeExperiment runRelposeExperiment(const SparseMap& map,
                                       const std::filesystem::path& dataset_dir,
                                       const RelposeExperimentOptions& options = {},
                                       const RelposeProgress& progress = {});

// Writes relpose.md, relpose.csv (tables, long format), relpose.json, relpose_pairs.csv and
// hloc_pairs.txt into
// `dir` (created when missing), atomically.
void writeRelposeTables(const RelposeExperiment& experiment, const std::filesystem::path& dir);

}  // namespace semloc
