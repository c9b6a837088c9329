#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semloc/io/dataset.h"
#include "semloc/io/trajectory.h"
#include "semloc/localization/localizer.h"

namespace semloc {

// One query frame of a sequence and what the localizer made of it.
struct FrameLocalization {
  int64_t timestamp_ns = 0;
  std::string key;
  LocalizationResult result;
  bool has_groundtruth = false;
  double error_m = -1, error_deg = -1;  // against the ground truth when both exist (pose >= 4)
  // The inline detector's time on this frame's image (reading, inference, decoding); < 0 when
  // the detections came from a file.
  double ms_detection = -1;
};

struct SequenceLocalization {
  std::vector<FrameLocalization> frames;  // in sequence order
  double wall_seconds = 0;

  // Successful frames (inliers >= min): the query's own timestamps, camera-to-world.
  Trajectory trajectory() const;
  // One line per frame: timestamp_ns,key,success,keypoints,candidates,matches,inliers,rms_px,
  // match_set,error_m,error_deg,ms_features,ms_retrieval,ms_matching,ms_ransac,ms_refinement,
  // ms_total (errors blank without ground truth), then ms_detection when a detector ran inline
  // (hasDetectionTimes). `timings` false leaves the ms columns out (a reproducible file).
  std::string framesCsv(bool timings = true) const;
  bool hasDetectionTimes() const;
  // Records the inline detector's time per image key (frames whose key is absent keep -1).
  void setDetectionTimes(const std::vector<std::pair<std::string, double>>& ms_by_key);
};

// Summary against the ground truth: success rate within 0.3 m / 5 deg (missing frames count as
// failures), median errors, and frames that are confidently wrong (inliers >= min, error
// beyond the bounds).
struct LocalizationSummary {
  int frames = 0, localized = 0, with_groundtruth = 0;
  int within_bounds = 0, confidently_wrong = 0;
  double success_rate = 0;                          // within_bounds / with_groundtruth
  double median_error_m = 0, median_error_deg = 0;  // over localized frames with ground truth
  double median_total_ms = 0;
  nlohmann::json toJson() const;
  std::string toText() const;
};
LocalizationSummary summarize(const SequenceLocalization& s, double bound_m = 0.3,
                              double bound_deg = 5.0);

// progress(done, total), called from one thread at a time.
using LocalizeProgress = std::function<void(size_t, size_t)>;

// Localizes every frame of a sequence (undistorted `gray/` images of the map's camera) with
// `threads` worker threads (TBB; 0 = all cores). Frame i uses the seed mixSeed(options.seed, i):
// the results do not depend on the thread count. Detections by image key; none when absent.
SequenceLocalization localizeSequence(const Localizer& localizer, const SequenceData& sequence,
                                      const DetectionSet* detections, int threads,
                                      const LocalizeProgress& progress = {});

// Writes trajectory.txt, frames.csv and (with ground truth) summary.json into `out_dir`.
void writeLocalization(const std::filesystem::path& out_dir, const SequenceLocalization& s,
                       const nlohmann::json& settings);

}  // namespace semloc
